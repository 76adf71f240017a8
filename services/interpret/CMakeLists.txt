# pbi-interpret: speech + gesture -> TaskRequests (common/interpretation), the program
# library's writer, intention recognition (common/intention). The logic is the
# pbi::interpret_service library; main.cpp parses the flags and runs it.
find_package(spdlog REQUIRED)
pbi_service(interpret
  SOURCES src/config.cpp src/entry_gate.cpp src/core.cpp src/bus_adapter.cpp src/service.cpp
  DEPS pbi::interpretation pbi::intention pbi::store pbi::bus pbi::app spdlog::spdlog)
# Without --config the shipped deploy/ folder is where relative paths start (its semantics.xml).
target_compile_definitions(pbi_interpret_service PRIVATE PBI_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy")
pbi_executable(pbi-interpret SOURCES main.cpp DEPS pbi::interpret_service CLI11::CLI11)
