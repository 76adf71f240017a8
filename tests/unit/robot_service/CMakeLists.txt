# pbi-robot's library without a bus: the planned path, the control clock and the config loader.
if(TARGET pbi_robot_service)
  pbi_test(robot_service_test SOURCES path_test.cpp control_clock_test.cpp config_test.cpp
    DEPS pbi::robot_service pbi_test_support LABELS unit)
endif()
