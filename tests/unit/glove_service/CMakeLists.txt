# pbi-glove's library without DDS: the streamer and the configuration.
if(TARGET pbi::glove_service)
  pbi_test(glove_service_test SOURCES glove_test.cpp DEPS pbi::glove_service pbi_test_support LABELS unit)
endif()
