# pbi-user's library without a bus: the config and scenario loader (which scenario file, and
# its refusals), what the person sees of the robots, and the messages the person writes.
pbi_test(user_service_test SOURCES config_test.cpp bus_adapter_test.cpp DEPS pbi::user_service pbi_test_support LABELS unit)
