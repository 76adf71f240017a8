# pbi::idl: the C++ types of every topic, generated from pbi.idl by fastddsgen
# (types and their CDR serialization with Fast CDR, no vendor runtime), plus their
# JSON conversion generated from the same file by gen_json.py. Nothing here is
# written by hand per type.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
find_program(FASTDDSGEN fastddsgen REQUIRED)

set(idl_src ${CMAKE_CURRENT_SOURCE_DIR}/pbi.idl)
set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/gen/pbi_idl)
set(gen_types ${gen_dir}/pbi.h ${gen_dir}/pbi.cxx)
set(gen_json ${gen_dir}/pbi_reflect.hpp ${gen_dir}/pbi_reflect.cpp)

add_custom_command(
  OUTPUT ${gen_types}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}
  COMMAND ${FASTDDSGEN} -replace -d ${gen_dir} ${idl_src} > ${CMAKE_CURRENT_BINARY_DIR}/fastddsgen.log
  # Only the types are used: each bus backend brings its own type support.
  COMMAND ${CMAKE_COMMAND} -E remove ${gen_dir}/pbiPubSubTypes.h ${gen_dir}/pbiPubSubTypes.cxx
  DEPENDS ${idl_src}
  COMMENT "fastddsgen: C++ types from pbi.idl")
add_custom_command(
  OUTPUT ${gen_json}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/gen_json.py ${idl_src} pbi.h ${gen_json}
  DEPENDS ${idl_src} ${CMAKE_CURRENT_SOURCE_DIR}/gen_json.py
  COMMENT "gen_json.py: JSON conversion from pbi.idl")

add_library(pbi_idl STATIC ${gen_types} ${gen_json})
add_library(pbi::idl ALIAS pbi_idl)
target_include_directories(pbi_idl
  PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/gen
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${gen_dir})
target_link_libraries(pbi_idl PUBLIC fastcdr nlohmann_json::nlohmann_json)
set_target_properties(pbi_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)
