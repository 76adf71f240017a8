# pbi-glove: glove samples on pbi/glove from a simulated user, a recording or a serial glove.
pbi_service(glove SOURCES src/config.cpp src/streamer.cpp src/service.cpp DEPS pbi::hand pbi::glove pbi::app pbi::bus)
pbi_executable(pbi-glove SOURCES main.cpp DEPS pbi::glove_service CLI11::CLI11)
