pbi_executable(pbi-bench-latency SOURCES latency_bench.cpp DEPS pbi::bus pbi::app pbi_test_support CLI11::CLI11)
