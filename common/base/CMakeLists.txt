# pbi::base: what every library shares and nothing else: the error types (base/error.hpp,
# base/status.hpp) and the file system with its one atomic replace (base/file_system.hpp).
pbi_library(base SOURCES src/file_system.cpp)
