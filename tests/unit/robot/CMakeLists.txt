pbi_test(robot_test
  SOURCES world_test.cpp sim_test.cpp planner_test.cpp executor_test.cpp mobile_executor_test.cpp node_test.cpp
  DEPS pbi::robot pbi_test_support)
target_compile_definitions(robot_test PRIVATE PBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The simulated manipulator (kind "arm").
pbi_test(arm_test SOURCES arm_kinematics_test.cpp arm_executor_test.cpp DEPS pbi::robot pbi_test_support)
target_compile_definitions(arm_test PRIVATE PBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
