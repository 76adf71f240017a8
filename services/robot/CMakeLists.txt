# pbi-robot: the executor of one robot over the bus (logic in common/robot).
pbi_executable(pbi-robot SOURCES main.cpp bus_adapter.cpp DEPS pbi::robot pbi::bus pbi::app CLI11::CLI11)
