# Faults: services SIGKILLed at random moments under pbi up (short form; the long
# form is `pbi bench faults`), and program model files under kill -9 during saves.
pbi_executable(pbi-test-model-saver SOURCES model_saver.cpp DEPS pbi::intention)
pbi_test(model_kill_test SOURCES model_kill_test.cpp DEPS pbi::intention pbi_test_support LABELS integration TIMEOUT 300)
add_dependencies(model_kill_test pbi-test-model-saver)

include(${CMAKE_CURRENT_SOURCE_DIR}/../e2e_test.cmake)
pbi_e2e_test(faults_test SOURCES faults_test.cpp RUNS pbi pbi-robot pbi-gesture pbi-speech pbi-interpret pbi-arbiter
             DEPS pbi::store TIMEOUT 300)
