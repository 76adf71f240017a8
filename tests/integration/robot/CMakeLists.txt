# pbi-robot in its own process, driven over DDS through every primitive.
pbi_test(robot_process_test SOURCES robot_process_test.cpp DEPS pbi_service_rig LABELS integration TIMEOUT 120)
add_dependencies(robot_process_test pbi-robot)
# pbi-robot's entry gate refuses non-finite and absurd commands and obstacles.
pbi_test(robot_gate_process_test SOURCES robot_gate_process_test.cpp DEPS pbi_service_rig LABELS integration TIMEOUT 120)
add_dependencies(robot_gate_process_test pbi-robot)
