# pbi-speech: spoken commands to SpeechEvents on pbi/speech (logic in common/speech).
pbi_executable(pbi-speech SOURCES main.cpp sources.cpp DEPS pbi::speech pbi::bus pbi::app CLI11::CLI11)
