pbi_test(intention_test
  SOURCES stats_test.cpp model_test.cpp network_test.cpp monitor_test.cpp store_test.cpp demo_test.cpp
  DEPS pbi::intention
  TIMEOUT 300)
target_compile_definitions(intention_test PRIVATE PBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
