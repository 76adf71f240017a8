# pbi-gesture: gesture spotting on pbi/glove (thesis 4.2), events on pbi/gesture.
add_library(pbi_gesture_service STATIC gesture_service.cpp)
target_include_directories(pbi_gesture_service PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pbi_gesture_service PUBLIC pbi::hand pbi::app)
pbi_warnings(pbi_gesture_service)
pbi_executable(pbi-gesture SOURCES main.cpp DEPS pbi_gesture_service pbi::bus pbi::app CLI11::CLI11 Threads::Threads)
