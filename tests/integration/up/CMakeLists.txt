# pbi up: starts, watches, restarts and stops the services of a launch file.
pbi_executable(pbi-test-exit SOURCES exit_after.cpp)
pbi_test(up_test SOURCES up_test.cpp DEPS pbi_test_support LABELS integration TIMEOUT 120)
add_dependencies(up_test pbi pbi-test-exit)
