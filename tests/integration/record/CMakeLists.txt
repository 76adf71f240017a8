# pbi record / replay / record info over DDS, each in its own process.
pbi_executable(pbi-test-record-pub SOURCES record_pub.cpp DEPS pbi::bus pbi::app)
pbi_test(record_process_test SOURCES record_process_test.cpp DEPS pbi_test_support pbi::record LABELS integration TIMEOUT 120)
add_dependencies(record_process_test pbi-test-record-pub pbi)
