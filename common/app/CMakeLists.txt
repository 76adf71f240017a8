# pbi::app: what every executable shares: clean exit on signals, structured logs.
find_package(spdlog REQUIRED)
pbi_library(app
  SOURCES src/shutdown.cpp src/log.cpp
  DEPS spdlog::spdlog Threads::Threads)
