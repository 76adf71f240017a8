cmake_minimum_required(VERSION 3.25)
project(pbi VERSION 0.1.0 LANGUAGES C CXX)

# Programming by Interaction: DDS microservices for teaching robots by speech and gesture.
# Layout and fixed decisions: see README.md.

set(PBI_DDS "fastdds" CACHE STRING "DDS vendor the bus is built on: fastdds or cyclonedds")
set_property(CACHE PBI_DDS PROPERTY STRINGS fastdds cyclonedds)
if(NOT PBI_DDS MATCHES "^(fastdds|cyclonedds)$")
  message(FATAL_ERROR "PBI_DDS='${PBI_DDS}': expected fastdds or cyclonedds")
endif()
option(PBI_WERROR "Treat compiler warnings in PBI's own code as errors" OFF)
option(PBI_BUILD_TESTS "Build the unit, integration and benchmark executables" ON)
# Folder names (common/<x>, services/<x>, tests/*/<x>) to leave out, e.g. "hmm;display"
# while one part of the tree is being rebuilt by someone else.
set(PBI_SKIP "" CACHE STRING "Library, service and test folders to leave out of the build")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Debug or Release" FORCE)
endif()
# Every executable (services, tools, tests, benchmarks) lands in build/bin, so that
# `pbi bench` and the integration tests find their siblings next to themselves.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Protobuf REQUIRED)
# The chosen vendor is required; the other one, when installed, is built too for the
# cross-vendor interop tests and benchmark (services always use the chosen one).
# In CI (PBI_REQUIRE_ALL, on when CI=true or PBI_REQUIRE_ALL=1) both are required, so the
# interop tests are never silently left out.
if("$ENV{CI}" STREQUAL "true" OR "$ENV{PBI_REQUIRE_ALL}" STREQUAL "1")
  set(pbi_require_all_default ON)
else()
  set(pbi_require_all_default OFF)
endif()
option(PBI_REQUIRE_ALL "Fail the configure when a vendor or data set a test needs is missing" ${pbi_require_all_default})
if(PBI_REQUIRE_ALL)
  set(pbi_other_vendor REQUIRED)
else()
  set(pbi_other_vendor QUIET)
endif()
find_package(fastcdr REQUIRED)   # both backends carry the CDR bytes of the fastddsgen types
if(PBI_DDS STREQUAL "fastdds")
  find_package(fastrtps REQUIRED)
  find_package(CycloneDDS ${pbi_other_vendor})
else()
  find_package(CycloneDDS REQUIRED)
  find_package(fastrtps ${pbi_other_vendor})
endif()

# Warnings for PBI's own targets (generated code is compiled without them).
function(pbi_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
  if(PBI_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# pbi_library(NAME SOURCES ... DEPS ...): common/<name> with its public include/ folder,
# exposed as pbi::<name>.
function(pbi_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(pbi_${name} STATIC ${ARG_SOURCES})
  add_library(pbi::${name} ALIAS pbi_${name})
  target_include_directories(pbi_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(pbi_${name} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  pbi_warnings(pbi_${name})
endfunction()

# pbi_service(NAME SOURCES ... DEPS ... [PRIVATE_DEPS ...]): the logic of the service in
# services/<name> (its src/ and public include/<name>_service/), as pbi::<name>_service.
# The service's main.cpp only parses flags and runs it; tests link the library.
function(pbi_service name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(pbi_${name}_service STATIC ${ARG_SOURCES})
  add_library(pbi::${name}_service ALIAS pbi_${name}_service)
  target_include_directories(pbi_${name}_service PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(pbi_${name}_service PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  pbi_warnings(pbi_${name}_service)
endfunction()

# pbi_executable(NAME SOURCES ... DEPS ...): a service, tool or benchmark in build/bin.
function(pbi_executable name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS})
  pbi_warnings(${name})
  install(TARGETS ${name} RUNTIME DESTINATION bin)
endfunction()

if(PBI_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # pbi_test(NAME SOURCES ... DEPS ... [LABELS ...]): one GoogleTest executable, each
  # TEST registered with CTest. Every test process gets its own DDS partition through
  # PBI_PARTITION (see common/bus), so parallel ctest runs never see each other.
  function(pbi_test name)
    cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
    add_executable(${name} ${ARG_SOURCES})
    target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main GTest::gmock)
    pbi_warnings(${name})
    if(NOT ARG_TIMEOUT)
      set(ARG_TIMEOUT 120)
    endif()
    # A GTEST_SKIP shows as skipped in ctest (and test.sh counts it), not as passed.
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30
      PROPERTIES TIMEOUT ${ARG_TIMEOUT} LABELS "${ARG_LABELS}" SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
  endfunction()
endif()

add_subdirectory(idl)
# Libraries, one per concern. Each folder is added when it exists, so a library can land
# on its own.
foreach(lib base app bus hmm hand glove gesture speech intention primitive robot arbitration store interpretation record web foxglove user)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/common/${lib}/CMakeLists.txt AND NOT lib IN_LIST PBI_SKIP)
    add_subdirectory(common/${lib})
  endif()
endforeach()
foreach(svc cli glove user gesture speech interpret arbiter robot display foxglove)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/services/${svc}/CMakeLists.txt AND NOT svc IN_LIST PBI_SKIP)
    add_subdirectory(services/${svc})
  endif()
endforeach()
if(PBI_BUILD_TESTS)
  add_subdirectory(tests)
endif()
