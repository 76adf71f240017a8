# pbi-arbiter and pbi-robot in their own processes, driven by TaskRequests over DDS.
pbi_test(arbiter_process_test SOURCES arbiter_process_test.cpp DEPS pbi_service_rig LABELS integration TIMEOUT 180)
add_dependencies(arbiter_process_test pbi-arbiter pbi-robot)
# Non-finite and absurd TaskRequests refused where they enter.
pbi_test(refusal_process_test SOURCES refusal_process_test.cpp DEPS pbi_service_rig LABELS integration TIMEOUT 120)
add_dependencies(refusal_process_test pbi-arbiter pbi-robot)
# Overload: the inbox lanes and pbi-arbiter's Overload (pbi::arbiter_service) without a
# bus, then pbi-arbiter flooded in its own process.
pbi_test(arbiter_overload_test SOURCES overload_test.cpp DEPS pbi::arbiter_service pbi_test_support LABELS unit TIMEOUT 60)
pbi_test(overload_process_test SOURCES overload_process_test.cpp DEPS pbi_service_rig LABELS integration TIMEOUT 120)
add_dependencies(overload_process_test pbi-arbiter pbi-robot)
