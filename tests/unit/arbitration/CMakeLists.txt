pbi_test(arbitration_test SOURCES policy_test.cpp arbiter_test.cpp DEPS pbi::arbitration pbi_test_support)
target_compile_definitions(arbitration_test PRIVATE PBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
