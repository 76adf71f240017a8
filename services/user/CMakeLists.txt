# pbi-user: the simulated person of the main job and the end-to-end tests (gloves + voice).
pbi_executable(pbi-user SOURCES main.cpp DEPS pbi::user pbi::bus pbi::app CLI11::CLI11)
