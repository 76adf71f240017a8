# What every end-to-end test's CMakeLists shares; each includes this file.
#
# pbi_e2e_test(NAME SOURCES file... RUNS target... [DEPS lib...] [TIMEOUT s] [LABELS l...])
#   A test that starts the executables RUNS (services, `pbi up`), added only when each of
#   them and each library of DEPS is in this build (PBI_SKIP may leave some out). It links
#   the service rig (tests/support) and DEPS, knows the source tree (PBI_SOURCE_DIR: the
#   deploy/ configs and launch files) and includes the headers the e2e tests share
#   (tests/e2e/scenario1: e2e_run.hpp, scenario1_checks.hpp). LABELS default to e2e.
#
# pbi_scenario_services: what thesis scenarios 1 and 2 run under `pbi up`
# (deploy/embedded.launch without the GUI): `pbi` and every service but pbi-display.
set(pbi_scenario_services pbi pbi-robot pbi-gesture pbi-speech pbi-interpret pbi-arbiter pbi-user)

function(pbi_e2e_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;RUNS;DEPS;LABELS" ${ARGN})
  pbi_targets_exist(have_all ${ARG_RUNS} ${ARG_DEPS})
  if(NOT have_all)
    return()
  endif()
  if(NOT ARG_LABELS)
    set(ARG_LABELS e2e)
  endif()
  pbi_test(${name} SOURCES ${ARG_SOURCES} DEPS pbi_service_rig ${ARG_DEPS} LABELS ${ARG_LABELS} TIMEOUT ${ARG_TIMEOUT})
  target_compile_definitions(${name} PRIVATE PBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/scenario1)
  add_dependencies(${name} ${ARG_RUNS})
endfunction()
