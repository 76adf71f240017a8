# pbi::user: a simulated person performing a scenario (hands, voice, waiting for the robot),
# without DDS; pbi-user (services/user) puts it on the bus.
pbi_library(user
  SOURCES src/scenario.cpp src/voice.cpp src/person.cpp
  DEPS pbi::hand pbi::base)
