pbi_test(app_test SOURCES config_test.cpp DEPS pbi::app)
