# Issue 14: the simulated arm (kind "arm") in pbi-robot processes.
#   arm_robots_test      the arm and the simulated Cye under one pbi-arbiter (process test)
#   arm_pick_place_test  a pick-and-place programmed and replayed by speech and pointing,
#                        every service its own process under `pbi up` (e2e)
foreach(t pbi-robot pbi-arbiter)
  if(NOT TARGET ${t})
    return()
  endif()
endforeach()
pbi_test(arm_robots_test SOURCES arm_robots_test.cpp DEPS pbi_test_support pbi::bus LABELS integration TIMEOUT 180)
target_compile_definitions(arm_robots_test PRIVATE PBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(arm_robots_test pbi-robot pbi-arbiter)
