pbi_test(intention_test
  SOURCES stats_test.cpp model_test.cpp network_test.cpp monitor_test.cpp store_test.cpp demo_test.cpp
  DEPS pbi::intention
  TIMEOUT 300)
target_compile_definitions(intention_test PRIVATE PBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# intention::MonitorSeam fed as pbi-interpret feeds it (seam_feed.hpp), against a reference
# Monitor and hand-worked cases.
pbi_test(intention_seam_test SOURCES monitor_seam_test.cpp DEPS pbi::intention pbi_test_support TIMEOUT 300)
target_compile_definitions(intention_seam_test PRIVATE PBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
