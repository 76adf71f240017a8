pbi_test(app_test SOURCES config_test.cpp DEPS pbi::app pbi_test_support)
pbi_test(app_inbox_test SOURCES inbox_test.cpp DEPS pbi::app)
pbi_test(app_service_loop_test SOURCES service_loop_test.cpp DEPS pbi::app)
