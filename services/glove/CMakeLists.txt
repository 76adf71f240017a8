# pbi-glove: glove samples on pbi/glove from a simulated user, a recording or a serial glove.
add_library(pbi_glove_service STATIC glove_service.cpp)
target_include_directories(pbi_glove_service PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pbi_glove_service PUBLIC pbi::hand pbi::app)
pbi_warnings(pbi_glove_service)
pbi_executable(pbi-glove SOURCES main.cpp DEPS pbi_glove_service pbi::bus pbi::app CLI11::CLI11)
