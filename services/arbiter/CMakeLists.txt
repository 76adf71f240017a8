# pbi-arbiter: prioritized, preemptive task execution over the bus (logic in common/arbitration).
# pbi::arbiter_service holds the config, the overload bounds, the stop order, the bus
# adapter and the service loop; main.cpp parses the flags and runs it.
find_package(spdlog REQUIRED)
pbi_service(arbiter
  SOURCES src/config.cpp src/overload.cpp src/stop_order.cpp src/bus_adapter.cpp src/service.cpp
  DEPS pbi::arbitration pbi::bus pbi::app pbi::idl
  PRIVATE_DEPS spdlog::spdlog)
pbi_executable(pbi-arbiter SOURCES main.cpp DEPS pbi::arbiter_service CLI11::CLI11)
