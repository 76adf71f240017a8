# pbi-interpret as its own process: hand-made speech and gesture events for every Table 5
# row, program commands, a malformed database; scenario 1's programming session end to end
# with pbi-arbiter and pbi-robot.
if(TARGET pbi-interpret AND TARGET pbi-arbiter AND TARGET pbi-robot)
  pbi_test(interpret_process_test SOURCES interpret_process_test.cpp
    DEPS pbi_service_rig pbi::store LABELS integration TIMEOUT 240)
  add_dependencies(interpret_process_test pbi-interpret pbi-arbiter pbi-robot pbi)
endif()

# In the running system: intention recognition inside pbi-interpret, with the
# real pbi-arbiter and pbi-robot (a taught program suggested, accepted, declined, restored).
if(TARGET pbi-interpret AND TARGET pbi-arbiter AND TARGET pbi-robot AND TARGET pbi::intention)
  pbi_test(intention_process_test SOURCES intention_process_test.cpp
    DEPS pbi_service_rig LABELS integration TIMEOUT 240)
  add_dependencies(intention_process_test pbi-interpret pbi-arbiter pbi-robot)
endif()
