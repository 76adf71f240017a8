# The ROS 2 bridge (issue 14): the executor against a fake robot (no DDS), the ROS 2
# messages' CDR bytes against a hand encoding, and pbi-robot kind ros2 with
# pbi-ros2-standin in separate processes, on this build's vendor and across vendors.
pbi_test(ros2_executor_test SOURCES ros2_executor_test.cpp DEPS pbi::robot)
pbi_test(ros2_wire_test SOURCES ros2_wire_test.cpp DEPS pbi::bus LABELS integration TIMEOUT 60)
