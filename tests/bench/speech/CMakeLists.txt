# pbi-bench-speech: the Measured table of issue 6 (corpus synthesized inside the run).
pbi_executable(pbi-bench-speech SOURCES bench_speech.cpp DEPS pbi::speech CLI11::CLI11)
target_include_directories(pbi-bench-speech PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit/speech)
target_compile_definitions(pbi-bench-speech PRIVATE PBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
