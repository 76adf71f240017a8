# pbi-bench-reflex: a spoken "stop" or the stop gesture to a still robot, stage by stage,
# through pbi-speech, pbi-gesture, pbi-interpret, pbi-arbiter and pbi-robot in their own
# processes, with each stage's floor.
pbi_targets_exist(reflex_services pbi-speech pbi-gesture pbi-interpret pbi-arbiter pbi-robot)
if(reflex_services)
  pbi_executable(pbi-bench-reflex SOURCES reflex_bench.cpp DEPS pbi::bus pbi::speech pbi::glove pbi::hand pbi_test_support CLI11::CLI11)
  target_include_directories(pbi-bench-reflex PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit/speech
    ${PROJECT_SOURCE_DIR}/tests/bench/speech ${PROJECT_SOURCE_DIR}/tests/bench/arbiter ${PROJECT_SOURCE_DIR}/tests/bench/latency)
  target_compile_definitions(pbi-bench-reflex PRIVATE PBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(pbi-bench-reflex pbi-speech pbi-gesture pbi-interpret pbi-arbiter pbi-robot)
  if(TARGET pbi-latency-plain-fastdds)
    add_dependencies(pbi-bench-reflex pbi-latency-plain-fastdds)
  endif()
  if(TARGET pbi-latency-plain-cyclonedds)
    add_dependencies(pbi-bench-reflex pbi-latency-plain-cyclonedds)
  endif()
endif()
if(TARGET pbi-bench-reflex AND PBI_BUILD_TESTS)
  # The quick run (~85 s): every spoken stop (flite slt and kal16, clean and pink 20 dB), every
  # stop by gesture and every stop in a running program (at its start, middle and end) is acted
  # on. Its timings are printed, not asserted.
  add_test(NAME ReflexBenchQuick COMMAND python3 ${PROJECT_SOURCE_DIR}/tests/bench/expect_figures.py
    reflex_stops_acted_clean==100 reflex_stops_acted_pink20==100 reflex_stops_acted_gesture==100
    reflex_stops_acted_program_start==100 reflex_stops_acted_program_middle==100 reflex_stops_acted_program_end==100
    -- $<TARGET_FILE:pbi-bench-reflex> --quick)
  set_tests_properties(ReflexBenchQuick PROPERTIES TIMEOUT 300 LABELS bench)
endif()
