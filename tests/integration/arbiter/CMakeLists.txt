# pbi-arbiter and pbi-robot in their own processes, driven by TaskRequests over DDS.
pbi_test(arbiter_process_test SOURCES arbiter_process_test.cpp DEPS pbi_service_rig LABELS integration TIMEOUT 180)
add_dependencies(arbiter_process_test pbi-arbiter pbi-robot)
# Non-finite and absurd TaskRequests refused where they enter.
pbi_test(refusal_process_test SOURCES refusal_process_test.cpp DEPS pbi_service_rig LABELS integration TIMEOUT 120)
add_dependencies(refusal_process_test pbi-arbiter pbi-robot)
# Overload: the inbox lanes, pbi-arbiter's Overload (pbi::arbiter_service) and
# pbi-interpret's GestureGate (header-only: its include folder, not its library) without a
# bus, then pbi-arbiter flooded in its own process.
pbi_test(arbiter_overload_test SOURCES overload_test.cpp DEPS pbi::arbiter_service pbi_test_support LABELS unit TIMEOUT 60)
target_include_directories(arbiter_overload_test PRIVATE ${PROJECT_SOURCE_DIR}/services/interpret/include)
pbi_test(overload_process_test SOURCES overload_process_test.cpp DEPS pbi_service_rig LABELS integration TIMEOUT 120)
add_dependencies(overload_process_test pbi-arbiter pbi-robot)
