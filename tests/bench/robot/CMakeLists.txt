# pbi-bench-robot: simulation speed (target >= 100x real time at 50 Hz control), A*
# planning time, Goto success over many seeded layouts, and the Stop round trip to a
# pbi-robot process.
pbi_executable(pbi-bench-robot SOURCES robot_bench.cpp DEPS pbi::robot pbi::bus pbi::app pbi_test_support CLI11::CLI11)
target_include_directories(pbi-bench-robot PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit/robot)  # test_util.hpp
add_dependencies(pbi-bench-robot pbi-robot)
