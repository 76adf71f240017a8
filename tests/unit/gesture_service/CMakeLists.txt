# pbi-gesture's library without DDS: the core, the loop's idle cadence, the configuration
# and the entry gate's check, the tools. The committed models (deploy/models/gesture.hmm)
# are what the core runs on.
if(TARGET pbi::gesture_service)
  pbi_test(gesture_service_test SOURCES core_test.cpp loop_test.cpp config_test.cpp tools_test.cpp
    DEPS pbi::gesture_service pbi_test_support LABELS unit)
  target_compile_definitions(gesture_service_test PRIVATE PBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
