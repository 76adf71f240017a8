# pbi::foxglove: the Foxglove WebSocket protocol (foxglove.websocket.v1) and a bridge of
# topics on common/web's server; the scenes Foxglove draws, derived from PBI's samples.
# No DDS in here: the service (services/foxglove) is the bus side.
pbi_library(foxglove
  SOURCES src/protocol.cpp src/bridge.cpp src/scene.cpp
  DEPS pbi::base pbi::web pbi::idl nlohmann_json::nlohmann_json)
