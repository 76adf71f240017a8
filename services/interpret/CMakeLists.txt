# pbi-interpret: speech + gesture -> TaskRequests (common/interpretation), the program library's writer.
find_package(spdlog REQUIRED)
pbi_executable(pbi-interpret SOURCES main.cpp bus_adapter.cpp monitor_seam.cpp
  DEPS pbi::interpretation pbi::intention pbi::store pbi::bus pbi::app CLI11::CLI11 spdlog::spdlog)
# Without --config the shipped deploy/semantics.xml is used.
target_compile_definitions(pbi-interpret PRIVATE PBI_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy")
