# pbi::arbitration: prioritized, preemptive task execution (thesis 5.3, Figures 11-13):
# the arbitration policy tree loaded from a YAML file and the Arbiter that runs one task
# per robot over primitives. No DDS in here; pbi-arbiter wraps it.
find_package(yaml-cpp REQUIRED)
pbi_library(arbitration
  SOURCES src/policy.cpp src/arbiter.cpp
  DEPS pbi::idl pbi::primitive
  PRIVATE_DEPS yaml-cpp)
