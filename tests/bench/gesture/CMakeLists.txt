# pbi-bench-gesture: the measured figures of issue 5 on simulated users never used in training.
pbi_executable(pbi-bench-gesture SOURCES bench_gesture.cpp DEPS pbi::hand CLI11::CLI11)
