# pbi-bench-gesture: the gesture recognizer's figures on simulated users never used in training.
pbi_executable(pbi-bench-gesture SOURCES bench_gesture.cpp DEPS pbi::gesture CLI11::CLI11)
if(PBI_BUILD_TESTS)
  # The quick run (300 training sentences, ~20 s) against the target: word accuracy after
  # adaptation on users never used in training >= 97 %.
  add_test(NAME GestureBenchQuick COMMAND python3 ${PROJECT_SOURCE_DIR}/tests/bench/expect_figures.py
    gesture_word_accuracy_after>=97 -- $<TARGET_FILE:pbi-bench-gesture> --quick)
  set_tests_properties(GestureBenchQuick PROPERTIES TIMEOUT 180 LABELS bench)
endif()
