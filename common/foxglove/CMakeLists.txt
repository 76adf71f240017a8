# pbi::foxglove: the Foxglove WebSocket protocol (foxglove.websocket.v1), a bridge of
# topics on common/web's server, the channels it offers for PBI's topics, and the scenes
# Foxglove draws, derived from PBI's samples. No DDS in here: the service
# (services/foxglove) and `pbi replay --foxglove` are the bus side. Foxglove's own JSON
# schemas of the derived channels come from @foxglove/schemas (npm ci in schemas/, run by
# deploy/install-deps.sh), embedded at build time.
set(schemas_dir ${CMAKE_CURRENT_SOURCE_DIR}/schemas)
if(NOT EXISTS ${schemas_dir}/node_modules/@foxglove/schemas/package.json)
  message(FATAL_ERROR "foxglove: ${schemas_dir}/node_modules/@foxglove/schemas is missing; run deploy/install-deps.sh")
endif()
find_program(NODE_EXECUTABLE node REQUIRED)
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/json_schemas.cpp
  COMMAND ${NODE_EXECUTABLE} ${schemas_dir}/embed.js ${CMAKE_CURRENT_BINARY_DIR}/json_schemas.cpp
  DEPENDS ${schemas_dir}/embed.js ${schemas_dir}/package-lock.json
  COMMENT "foxglove: embedding Foxglove's JSON schemas" VERBATIM)

pbi_library(foxglove
  SOURCES src/protocol.cpp src/bridge.cpp src/scene.cpp src/offers.cpp src/replay.cpp ${CMAKE_CURRENT_BINARY_DIR}/json_schemas.cpp
  DEPS pbi::base pbi::web pbi::record pbi::idl nlohmann_json::nlohmann_json)
