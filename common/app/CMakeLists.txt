# pbi::app: what every executable shares: clean exit on signals, structured logs, the
# config file.
find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)
pbi_library(app
  SOURCES src/shutdown.cpp src/log.cpp src/config.cpp src/service_loop.cpp src/service_main.cpp
  DEPS pbi::base spdlog::spdlog yaml-cpp Threads::Threads)
