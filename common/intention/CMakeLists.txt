# pbi::intention: program CDHMMs (thesis 6.1), the shared-garbage network and the Viterbi
# with dynamic garbage collection (6.2), the online update (6.1.2, appendix C), the
# Monitor pbi-interpret drives, observation sequences from the robot simulator, and PNG
# pictures of the trellis. No DDS in here.
find_package(PNG REQUIRED)
pbi_library(intention
  SOURCES src/stats.cpp src/model.cpp src/network.cpp src/monitor.cpp src/simulate.cpp src/plot.cpp
  DEPS pbi::idl pbi::robot Eigen3::Eigen
  PRIVATE_DEPS PNG::PNG)
