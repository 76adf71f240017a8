# pbi-arbiter's library without a bus: the stop order and the config loader.
if(TARGET pbi_arbiter_service)
  pbi_test(arbiter_service_test SOURCES stop_order_test.cpp config_test.cpp DEPS pbi::arbiter_service pbi_test_support
    LABELS unit)
endif()
