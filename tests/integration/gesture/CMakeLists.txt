# pbi-glove (simulated user) -> pbi-gesture over DDS, two processes.
if(TARGET pbi-glove AND TARGET pbi-gesture)
  pbi_test(gesture_processes_test SOURCES gesture_processes_test.cpp DEPS pbi_service_rig nlohmann_json::nlohmann_json
    LABELS integration)
  add_dependencies(gesture_processes_test pbi-glove pbi-gesture)
endif()
# pbi-gesture's entry gate refuses non-finite and absurd glove samples.
if(TARGET pbi-glove AND TARGET pbi-gesture)
  pbi_test(gesture_gate_process_test SOURCES gesture_gate_process_test.cpp
    DEPS pbi_service_rig nlohmann_json::nlohmann_json LABELS integration TIMEOUT 120)
  add_dependencies(gesture_gate_process_test pbi-glove pbi-gesture)
endif()
