# pbi-bench-foxglove: robot states at the robot's 50 Hz through pbi-foxglove (its own
# process) to 1, 5 and 20 Foxglove WebSocket clients subscribed to every channel, the
# delay from the sample's stamp to each client, the bridge's CPU, and `pbi topic echo`
# of the same stream as the baseline.
if(TARGET pbi-foxglove AND TARGET pbi AND TARGET pbi_test_support)
  pbi_executable(pbi-bench-foxglove SOURCES foxglove_bench.cpp DEPS pbi::bus pbi::foxglove pbi_test_support CLI11::CLI11)
  add_dependencies(pbi-bench-foxglove pbi-foxglove pbi)
endif()
if(TARGET pbi-bench-foxglove AND PBI_BUILD_TESTS)
  # The quick run: every client got the stream (no figure missing); timings printed only.
  add_test(NAME FoxgloveBenchQuick COMMAND python3 ${PROJECT_SOURCE_DIR}/tests/bench/expect_figures.py
    foxglove_clients_served_20==20 -- $<TARGET_FILE:pbi-bench-foxglove> --quick)
  set_tests_properties(FoxgloveBenchQuick PROPERTIES TIMEOUT 180 LABELS bench)
endif()
