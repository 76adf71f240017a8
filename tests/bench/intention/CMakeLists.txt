# pbi-bench-intention: per-observation step time of the intention network against the
# number of programs, and suggestion quality on seeded random program libraries.
pbi_executable(pbi-bench-intention SOURCES intention_bench.cpp DEPS pbi::intention CLI11::CLI11)
target_compile_definitions(pbi-bench-intention PRIVATE PBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
