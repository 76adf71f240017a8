# common/hmm: continuous-density HMMs (thesis 4.2): models, embedded Baum-Welch, token-passing
# recognition, MLLR, protobuf model files, HResults-style scoring.
protobuf_generate_cpp(HMM_PROTO_SRCS HMM_PROTO_HDRS proto/hmm.proto)
add_library(pbi_hmm_proto STATIC ${HMM_PROTO_SRCS})
target_link_libraries(pbi_hmm_proto PUBLIC protobuf::libprotobuf)
target_include_directories(pbi_hmm_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})

pbi_library(hmm
  SOURCES
    src/model.cpp
    src/emission.cpp
    src/chain.cpp
    src/train.cpp
    src/recognizer.cpp
    src/mllr.cpp
    src/score.cpp
    src/io.cpp
    src/synth.cpp
    src/uea_ts.cpp
    src/features.cpp
    src/isolated.cpp
  DEPS pbi::base Eigen3::Eigen Threads::Threads
  PRIVATE_DEPS pbi_hmm_proto)
