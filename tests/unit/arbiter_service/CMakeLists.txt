# pbi-arbiter's library without a bus: the stop order and the config loader.
if(TARGET pbi_arbiter_service)
  pbi_test(arbiter_service_test SOURCES stop_order_test.cpp config_test.cpp DEPS pbi::arbiter_service LABELS unit)
  target_compile_definitions(arbiter_service_test PRIVATE PBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
