# The ROS 2 bridge: the executor against a fake robot (no DDS), the ROS 2
# messages' CDR bytes against a hand encoding, and pbi-robot kind ros2 with
# pbi-ros2-standin in separate processes, on this build's vendor and across vendors.
# Each part only when what it tests is in the build (PBI_SKIP).
if(TARGET pbi_robot)
  pbi_test(ros2_executor_test SOURCES ros2_executor_test.cpp DEPS pbi::robot)
endif()
pbi_test(ros2_wire_test SOURCES ros2_wire_test.cpp DEPS pbi::bus LABELS integration TIMEOUT 60)
if(TARGET pbi-robot AND TARGET pbi-ros2-standin)
  pbi_test(ros2_bridge_test SOURCES ros2_bridge_test.cpp DEPS pbi_service_rig LABELS integration TIMEOUT 120)
  add_dependencies(ros2_bridge_test pbi-robot pbi-ros2-standin)
  if(TARGET pbi-ros2-standin-fastdds AND TARGET pbi-ros2-standin-cyclonedds)
    # The stand-in on each vendor (services/robot), for the cross-vendor run (bridge on one,
    # robot on the other).
    add_dependencies(ros2_bridge_test pbi-ros2-standin-fastdds pbi-ros2-standin-cyclonedds)
    target_compile_definitions(ros2_bridge_test PRIVATE PBI_ROS2_CROSS_VENDOR=1)
  endif()
endif()
if(TARGET pbi-robot AND TARGET pbi-ros2-standin AND TARGET pbi-arbiter)
  # The ROS 2 robot and the simulated Cye under one pbi-arbiter.
  pbi_test(ros2_arbiter_test SOURCES ros2_arbiter_test.cpp DEPS pbi_service_rig LABELS integration TIMEOUT 180)
  add_dependencies(ros2_arbiter_test pbi-robot pbi-ros2-standin pbi-arbiter)
endif()
