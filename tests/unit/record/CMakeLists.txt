# pbi::record without a bus: the MCAP writer and reader against the specification's
# layout, damaged files, the recorder's files and counts, the replayer's timing.
pbi_test(record_mcap_test SOURCES mcap_test.cpp DEPS pbi::record)
pbi_test(record_recorder_test SOURCES recorder_test.cpp DEPS pbi::record pbi_test_support)
pbi_test(record_replayer_test SOURCES replayer_test.cpp DEPS pbi::record pbi_test_support)
pbi_test(record_compare_test SOURCES compare_test.cpp DEPS pbi::record)
