# pbi-foxglove: PBI's topics over the Foxglove WebSocket protocol. Foxglove's own JSON
# schemas of the derived channels come from @foxglove/schemas (npm ci in schemas/, run by
# deploy/install-deps.sh), embedded at build time.
find_package(spdlog REQUIRED)
set(schemas_dir ${CMAKE_CURRENT_SOURCE_DIR}/schemas)
if(NOT EXISTS ${schemas_dir}/node_modules/@foxglove/schemas/package.json)
  message(FATAL_ERROR "pbi-foxglove: ${schemas_dir}/node_modules/@foxglove/schemas is missing; run deploy/install-deps.sh")
endif()
find_program(NODE_EXECUTABLE node REQUIRED)
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/json_schemas.cpp
  COMMAND ${NODE_EXECUTABLE} ${schemas_dir}/embed.js ${CMAKE_CURRENT_BINARY_DIR}/json_schemas.cpp
  DEPENDS ${schemas_dir}/embed.js ${schemas_dir}/package-lock.json
  COMMENT "pbi-foxglove: embedding Foxglove's JSON schemas" VERBATIM)

pbi_service(foxglove
  SOURCES src/config.cpp src/service.cpp ${CMAKE_CURRENT_BINARY_DIR}/json_schemas.cpp
  DEPS pbi::foxglove pbi::web pbi::record pbi::app pbi::bus pbi::idl
  PRIVATE_DEPS spdlog::spdlog)

pbi_executable(pbi-foxglove SOURCES main.cpp DEPS pbi::foxglove_service CLI11::CLI11)
