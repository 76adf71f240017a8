# pbi-display's logic (no DDS): browser messages to topics, the ghost, the map encoding.
if(TARGET pbi_display_core)
  pbi_test(display_test SOURCES display_test.cpp ghost_test.cpp planned_path_test.cpp DEPS pbi_display_core LABELS unit)
endif()
if(TARGET pbi_display_core)
  pbi_test(display_access_test SOURCES access_test.cpp DEPS pbi_display_core LABELS unit)
endif()
