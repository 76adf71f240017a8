# The simulated arm (kind "arm") in pbi-robot processes.
#   arm_robots_test      the arm and the simulated Cye under one pbi-arbiter (process test)
#   arm_pick_place_test  a pick-and-place programmed and replayed by speech and pointing,
#                        every service its own process under `pbi up` (e2e)
foreach(t pbi-robot pbi-arbiter)
  if(NOT TARGET ${t})
    return()
  endif()
endforeach()
pbi_test(arm_robots_test SOURCES arm_robots_test.cpp DEPS pbi_service_rig LABELS integration TIMEOUT 180)
add_dependencies(arm_robots_test pbi-robot pbi-arbiter)
include(${CMAKE_CURRENT_SOURCE_DIR}/../e2e_test.cmake)
pbi_e2e_test(arm_pick_place_test SOURCES arm_pick_place_test.cpp RUNS ${pbi_scenario_services} DEPS pbi::store TIMEOUT 420)
