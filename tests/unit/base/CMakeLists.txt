# common/base: the one atomic replace and the fault-injecting file system.
pbi_test(base_test SOURCES file_system_test.cpp DEPS pbi::base pbi_test_support LABELS unit)
