# pbi::speech: command recognition (thesis 4.3) with PocketSphinx 0.8: the JSGF grammar,
# a phone-loop confidence with rejection, an energy VAD splitting a stream into
# utterances with word times, audio file reading and resampling (libsoxr). No DDS in here.
find_package(PkgConfig REQUIRED)
# sphinxbase.pc names an include dir that does not exist: use the variables, not IMPORTED_TARGET.
pkg_check_modules(POCKETSPHINX REQUIRED pocketsphinx sphinxbase)
# Resampling of other input rates to 16 kHz.
pkg_check_modules(SOXR REQUIRED IMPORTED_TARGET soxr)
pbi_library(speech
  SOURCES src/recognizer.cpp src/stream.cpp src/audio.cpp
  DEPS)
target_include_directories(pbi_speech SYSTEM PRIVATE ${POCKETSPHINX_INCLUDE_DIRS})
target_link_libraries(pbi_speech PRIVATE ${POCKETSPHINX_LIBRARIES} PkgConfig::SOXR)
