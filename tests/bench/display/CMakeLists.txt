# pbi-bench-display: robot states through pbi-display's core and web server to 20
# WebSocket clients at once: the update rate each client receives and the delay.
if(TARGET pbi::display_service)
  pbi_executable(pbi-bench-display SOURCES display_bench.cpp DEPS pbi::display_service CLI11::CLI11)
endif()
# Smoke: the quick run ends with its last figure.
if(TARGET pbi-bench-display AND PBI_BUILD_TESTS)
  add_test(NAME DisplayBenchQuick COMMAND pbi-bench-display --quick)
  set_tests_properties(DisplayBenchQuick PROPERTIES TIMEOUT 120 LABELS bench
                       PASS_REGULAR_EXPRESSION "BENCH display_ghost_coverage_ms [0-9.]+ ms")
endif()
