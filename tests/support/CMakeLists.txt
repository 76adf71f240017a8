# Helpers shared by the unit, integration and end-to-end tests and the benchmarks:
# child processes (process.hpp), sample logs (sample_log.hpp), message builders
# (messages.hpp), the ServiceRig that starts services for a test (service_rig.hpp) and
# the arbiter's heartbeats played by a test (heartbeats.hpp). Header-only beside them:
# service_command.hpp, reader_log.hpp, matched.hpp, log_reads.hpp, cdr_bytes.hpp, config_text.hpp,
# and a Status checked in one line: succeeded.hpp (under gtest), must.hpp (benchmarks, peers).
add_library(pbi_test_support STATIC process.cpp)
target_include_directories(pbi_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
pbi_warnings(pbi_test_support)

add_library(pbi_service_rig STATIC service_rig.cpp heartbeats.cpp)
target_link_libraries(pbi_service_rig PUBLIC pbi_test_support pbi::bus GTest::gtest)
target_compile_definitions(pbi_service_rig PRIVATE PBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
pbi_warnings(pbi_service_rig)
