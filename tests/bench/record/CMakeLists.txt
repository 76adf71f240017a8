# pbi-bench-record: record and replay throughput of the MCAP recorder, glove- and map-sized.
pbi_executable(pbi-bench-record SOURCES record_bench.cpp DEPS pbi::record pbi_test_support CLI11::CLI11)
