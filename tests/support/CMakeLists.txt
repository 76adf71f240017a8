# Helpers shared by the integration and end-to-end tests (child processes).
add_library(pbi_test_support STATIC process.cpp)
target_include_directories(pbi_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
pbi_warnings(pbi_test_support)
