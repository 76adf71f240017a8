# Issue 15, faults: services SIGKILLed at random moments under pbi up (short form; the long
# form is `pbi bench faults`), and program model files under kill -9 during saves.
pbi_executable(pbi-test-model-saver SOURCES model_saver.cpp DEPS pbi::intention)
pbi_test(model_kill_test SOURCES model_kill_test.cpp DEPS pbi::intention pbi_test_support LABELS integration TIMEOUT 300)
add_dependencies(model_kill_test pbi-test-model-saver)

set(fault_services pbi-robot pbi-gesture pbi-speech pbi-interpret pbi-arbiter)
pbi_targets_exist(have_all pbi pbi_store ${fault_services})
if(have_all)
  pbi_test(faults_test SOURCES faults_test.cpp DEPS pbi_test_support pbi::bus pbi::store LABELS e2e TIMEOUT 300)
  target_compile_definitions(faults_test PRIVATE PBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(faults_test pbi ${fault_services})
endif()
