# pbi::record: MCAP files written and read from the specification (https://mcap.dev/spec),
# with the IDL as schema (omgidl) and the CDR bytes as they travelled (cdr); the recorder
# and replayer logic (no DDS), and the small bus adapter that feeds them.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED libzstd)
pkg_check_modules(LZ4 REQUIRED liblz4)

# The schema text of every channel is idl/pbi.idl, embedded at build time.
set(idl_file ${PROJECT_SOURCE_DIR}/idl/pbi.idl)
set(gen_header ${CMAKE_CURRENT_BINARY_DIR}/gen/record_gen/pbi_idl_text.hpp)
add_custom_command(
  OUTPUT ${gen_header}
  COMMAND ${CMAKE_COMMAND} -DIN=${idl_file} -DOUT=${gen_header} -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_idl.cmake
  DEPENDS ${idl_file} ${CMAKE_CURRENT_SOURCE_DIR}/embed_idl.cmake
  COMMENT "record: embedding pbi.idl as the MCAP schema text")

pbi_library(record
  SOURCES src/crc32.cpp src/mcap_writer.cpp src/mcap_reader.cpp src/schema.cpp src/recorder.cpp
          src/replayer.cpp src/bus_bridge.cpp src/compare.cpp ${gen_header}
  DEPS pbi::base pbi::bus
  PRIVATE_DEPS ${ZSTD_LIBRARIES} ${LZ4_LIBRARIES} Threads::Threads)
target_include_directories(pbi_record PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/gen ${ZSTD_INCLUDE_DIRS} ${LZ4_INCLUDE_DIRS})
