# pbi::base: what every library shares and nothing else: the error types.
add_library(pbi_base INTERFACE)
add_library(pbi::base ALIAS pbi_base)
target_include_directories(pbi_base INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
