# pbi-arbiter: prioritized, preemptive task execution over the bus (logic in common/arbitration).
find_package(spdlog REQUIRED)
pbi_executable(pbi-arbiter SOURCES main.cpp bus_adapter.cpp overload.cpp DEPS pbi::arbitration pbi::bus pbi::app CLI11::CLI11 spdlog::spdlog)
