# pbi-gesture: gesture spotting on pbi/glove (thesis 4.2), events on pbi/gesture.
pbi_service(gesture
  SOURCES src/config.cpp src/entry_gate.cpp src/core.cpp src/service.cpp src/tools.cpp
  DEPS pbi::gesture pbi::hand pbi::app pbi::bus)
pbi_executable(pbi-gesture SOURCES main.cpp DEPS pbi::gesture_service CLI11::CLI11)
