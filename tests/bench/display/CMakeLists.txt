# pbi-bench-display: robot states through pbi-display's core and web server to 20
# WebSocket clients at once: the update rate each client receives and the delay.
if(TARGET pbi_display_core)
  pbi_executable(pbi-bench-display SOURCES display_bench.cpp DEPS pbi_display_core CLI11::CLI11)
endif()
