# common/store: the program library on disk (protobuf, one file replaced atomically) and
# its file written through base::FileSystem (the one atomic replace).
protobuf_generate_cpp(STORE_PROTO_SRCS STORE_PROTO_HDRS proto/library.proto)
add_library(pbi_store_proto STATIC ${STORE_PROTO_SRCS})
target_link_libraries(pbi_store_proto PUBLIC protobuf::libprotobuf)
target_include_directories(pbi_store_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})

pbi_library(store
  SOURCES src/library.cpp
  DEPS pbi::base pbi::idl
  PRIVATE_DEPS pbi_store_proto)
