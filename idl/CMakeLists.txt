# pbi::idl: the C++ types of every topic, generated from pbi.idl by fastddsgen
# (types and their CDR serialization with Fast CDR, no vendor runtime), plus their
# JSON conversion generated from the same file by gen_json.py. Nothing here is
# written by hand per type.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
find_program(FASTDDSGEN fastddsgen REQUIRED)

set(idl_src ${CMAKE_CURRENT_SOURCE_DIR}/pbi.idl)
set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/gen/pbi_idl)
set(gen_types ${gen_dir}/pbi.h ${gen_dir}/pbi.cxx)
set(gen_json ${gen_dir}/pbi_reflect.hpp ${gen_dir}/pbi_reflect.cpp ${gen_dir}/pbi_finite.hpp ${gen_dir}/pbi_finite.cpp)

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

# pbi::ros2_idl: the ROS 2 messages the ROS 2 robot bridge speaks (idl/ros2/*.idl, written
# from the ROS 2 .msg definitions with ROS 2's DDS names geometry_msgs::msg::dds_::Twist_),
# C++ types by fastddsgen as for pbi.idl; both bus backends carry their Fast CDR bytes.
set(ros2_idl_names builtin_interfaces std_msgs geometry_msgs nav_msgs rmw_dds_common)
set(ros2_gen_dir ${CMAKE_CURRENT_BINARY_DIR}/gen/ros2_idl)
set(ros2_gen_types)
set(ros2_idl_files)
foreach(n ${ros2_idl_names})
  list(APPEND ros2_idl_files ${CMAKE_CURRENT_SOURCE_DIR}/ros2/${n}.idl)
endforeach()
foreach(n ${ros2_idl_names})
  add_custom_command(
    OUTPUT ${ros2_gen_dir}/${n}.h ${ros2_gen_dir}/${n}.cxx
    COMMAND ${CMAKE_COMMAND} -E make_directory ${ros2_gen_dir}
    COMMAND ${FASTDDSGEN} -replace -d ${ros2_gen_dir} -I ${CMAKE_CURRENT_SOURCE_DIR}/ros2
            ${CMAKE_CURRENT_SOURCE_DIR}/ros2/${n}.idl > ${CMAKE_CURRENT_BINARY_DIR}/fastddsgen-ros2-${n}.log
    COMMAND ${CMAKE_COMMAND} -E remove ${ros2_gen_dir}/${n}PubSubTypes.h ${ros2_gen_dir}/${n}PubSubTypes.cxx
    DEPENDS ${ros2_idl_files}
    COMMENT "fastddsgen: ROS 2 message types from ros2/${n}.idl")
  list(APPEND ros2_gen_types ${ros2_gen_dir}/${n}.h ${ros2_gen_dir}/${n}.cxx)
endforeach()
add_library(pbi_ros2_idl STATIC ${ros2_gen_types})
add_library(pbi::ros2_idl ALIAS pbi_ros2_idl)
target_include_directories(pbi_ros2_idl PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/gen PRIVATE ${ros2_gen_dir})
target_link_libraries(pbi_ros2_idl PUBLIC fastcdr)
set_target_properties(pbi_ros2_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)

# pbi::bus_idl: the bus's own readiness topic (bus.idl), used only inside common/bus.
set(bus_gen_dir ${CMAKE_CURRENT_BINARY_DIR}/gen/bus_idl)
add_custom_command(
  OUTPUT ${bus_gen_dir}/bus.h ${bus_gen_dir}/bus.cxx
  COMMAND ${CMAKE_COMMAND} -E make_directory ${bus_gen_dir}
  COMMAND ${FASTDDSGEN} -replace -d ${bus_gen_dir} ${CMAKE_CURRENT_SOURCE_DIR}/bus.idl > ${CMAKE_CURRENT_BINARY_DIR}/fastddsgen-bus.log
  COMMAND ${CMAKE_COMMAND} -E remove ${bus_gen_dir}/busPubSubTypes.h ${bus_gen_dir}/busPubSubTypes.cxx
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bus.idl
  COMMENT "fastddsgen: the bus's readiness type from bus.idl")
add_library(pbi_bus_idl STATIC ${bus_gen_dir}/bus.h ${bus_gen_dir}/bus.cxx)
add_library(pbi::bus_idl ALIAS pbi_bus_idl)
target_include_directories(pbi_bus_idl PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/gen PRIVATE ${bus_gen_dir})
target_link_libraries(pbi_bus_idl PUBLIC fastcdr)
set_target_properties(pbi_bus_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)
