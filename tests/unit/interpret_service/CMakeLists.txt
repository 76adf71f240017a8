# pbi-interpret's library without a bus: its config, its entry gate and gesture gate, and the Core's routes
# between the interpreter, the library keeper and the intention seam (which it trains
# through the same messages as tests/unit/intention's seam test, seam_feed.hpp).
if(TARGET pbi::interpret_service)
  pbi_test(interpret_service_test SOURCES config_test.cpp entry_gate_test.cpp gesture_gate_test.cpp core_test.cpp
    DEPS pbi::interpret_service pbi_test_support LABELS unit TIMEOUT 300)
  target_include_directories(interpret_service_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit/intention)
  target_compile_definitions(interpret_service_test PRIVATE PBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
