# pbi-speech: spoken commands to SpeechEvents on pbi/speech (logic in common/speech).
# A live microphone through PulseAudio's simple API ...
find_package(PkgConfig REQUIRED)
pkg_check_modules(PULSE_SIMPLE REQUIRED IMPORTED_TARGET libpulse-simple)
# ... and through ALSA (libasound2-dev).
pkg_check_modules(ALSA REQUIRED IMPORTED_TARGET alsa)
pbi_executable(pbi-speech SOURCES main.cpp sources.cpp pulse.cpp alsa.cpp DEPS pbi::speech pbi::bus pbi::app CLI11::CLI11)
target_link_libraries(pbi-speech PRIVATE PkgConfig::PULSE_SIMPLE PkgConfig::ALSA)
