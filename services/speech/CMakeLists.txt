# pbi-speech: spoken commands to SpeechEvents on pbi/speech. The decoding is common/speech;
# this library is the service: its config, its audio sources, the entry gate of pbi/audio,
# the pbi/speech writer and SpeechService. main.cpp parses the flags and runs it.
# A live microphone through PulseAudio's simple API ...
find_package(PkgConfig REQUIRED)
pkg_check_modules(PULSE_SIMPLE REQUIRED IMPORTED_TARGET libpulse-simple)
# ... and through ALSA (libasound2-dev).
pkg_check_modules(ALSA REQUIRED IMPORTED_TARGET alsa)
pbi_service(speech
  SOURCES src/config.cpp src/audio_source.cpp src/file_source.cpp src/topic_source.cpp
          src/microphone_source.cpp src/pulse.cpp src/alsa.cpp src/entry_gate.cpp src/bus_adapter.cpp
          src/service.cpp
  DEPS pbi::speech pbi::bus pbi::app pbi::idl
  PRIVATE_DEPS PkgConfig::PULSE_SIMPLE PkgConfig::ALSA)
pbi_executable(pbi-speech SOURCES main.cpp DEPS pbi::speech_service CLI11::CLI11)
