# pbi-glove (simulated user) -> pbi-gesture over DDS, two processes.
if(TARGET pbi-glove AND TARGET pbi-gesture)
  pbi_test(gesture_processes_test SOURCES gesture_processes_test.cpp DEPS pbi_test_support nlohmann_json::nlohmann_json
    LABELS integration)
  target_compile_definitions(gesture_processes_test PRIVATE PBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(gesture_processes_test pbi-glove pbi-gesture)
endif()
# Issue 15: pbi-gesture's entry gate refuses non-finite and absurd glove samples.
if(TARGET pbi-glove AND TARGET pbi-gesture)
  pbi_test(gesture_gate_process_test SOURCES gesture_gate_process_test.cpp
    DEPS pbi_test_support pbi::bus nlohmann_json::nlohmann_json LABELS integration TIMEOUT 120)
  target_compile_definitions(gesture_gate_process_test PRIVATE PBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(gesture_gate_process_test pbi-glove pbi-gesture)
endif()
