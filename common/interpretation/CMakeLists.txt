# common/interpretation: the semantics database (thesis Table 5, an XML file users edit),
# fusion of speech and gesture in time, addressing, the programming mode, and the keeper
# of the program library (pbi/program/command in, pbi/program/library out). No DDS.
find_package(tinyxml2 REQUIRED)
pbi_library(interpretation
  SOURCES src/semantics.cpp src/interpreter.cpp src/library_keeper.cpp
  DEPS pbi::idl pbi::store
  PRIVATE_DEPS tinyxml2::tinyxml2)
