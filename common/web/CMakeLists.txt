# pbi::web: an HTTP + WebSocket server (Boost.Beast) that serves in-memory assets and
# fans live state out to any number of browsers, each with its own bounded outbox
# (state coalesced to the latest per slot, events in a bounded ring). No DDS in here.
find_package(Boost 1.74 REQUIRED)
pbi_library(web
  SOURCES src/outbox.cpp src/hub.cpp src/server.cpp src/access.cpp
  DEPS pbi::base Boost::boost nlohmann_json::nlohmann_json Threads::Threads)
