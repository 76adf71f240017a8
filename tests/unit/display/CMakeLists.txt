# pbi-display's library (no DDS in these): browser messages to topics, the ghost, the map
# encoding, the configuration, the job queue of the bus adapter.
if(TARGET pbi::display_service)
  pbi_test(display_test SOURCES display_test.cpp ghost_test.cpp planned_path_test.cpp DEPS pbi::display_service LABELS unit)
  pbi_test(display_access_test SOURCES access_test.cpp DEPS pbi::display_service LABELS unit)
  pbi_test(display_config_test SOURCES config_test.cpp job_queue_test.cpp DEPS pbi::display_service pbi_test_support
    LABELS unit)
endif()
