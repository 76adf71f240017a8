# pbi-foxglove: PBI's topics over the Foxglove WebSocket protocol (common/foxglove), with
# the bus as the bridge's source.
find_package(spdlog REQUIRED)
pbi_service(foxglove
  SOURCES src/config.cpp src/service.cpp
  DEPS pbi::foxglove pbi::web pbi::record pbi::app pbi::bus pbi::idl
  PRIVATE_DEPS spdlog::spdlog)

pbi_executable(pbi-foxglove SOURCES main.cpp DEPS pbi::foxglove_service CLI11::CLI11)
