# pbi::intention: program CDHMMs (thesis 6.1), the shared-garbage network and the Viterbi
# with dynamic garbage collection (6.2), the online update (6.1.2, appendix C), the
# Monitor and the MonitorSeam pbi-interpret drives, model files (protobuf), observation
# sequences from the robot simulator, and PNG pictures of the trellis. No DDS in here.
find_package(PNG REQUIRED)
find_package(spdlog REQUIRED)
protobuf_generate_cpp(INTENTION_PROTO_SRCS INTENTION_PROTO_HDRS proto/intention.proto)
add_library(pbi_intention_proto STATIC ${INTENTION_PROTO_SRCS})
target_link_libraries(pbi_intention_proto PUBLIC protobuf::libprotobuf)
target_include_directories(pbi_intention_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})

pbi_library(intention
  SOURCES src/stats.cpp src/model.cpp src/network.cpp src/monitor.cpp src/monitor_seam.cpp src/store.cpp src/simulate.cpp
          src/plot.cpp
  DEPS pbi::base pbi::idl pbi::robot Eigen3::Eigen
  PRIVATE_DEPS PNG::PNG pbi_intention_proto pbi::app spdlog::spdlog)
