# pbi-user: the simulated person of the main job and the end-to-end tests (gloves + voice).
# The person is common/user; this library is the service: its config (the scenario read and
# parsed), what it sees of the robots, the messages it writes, and UserService.
pbi_service(user
  SOURCES src/config.cpp src/bus_adapter.cpp src/service.cpp
  DEPS pbi::user pbi::bus pbi::app pbi::idl)
pbi_executable(pbi-user SOURCES main.cpp DEPS pbi::user_service CLI11::CLI11)
