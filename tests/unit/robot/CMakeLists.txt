pbi_test(robot_test
  SOURCES mobile_executor_test.cpp
  DEPS pbi::robot)
