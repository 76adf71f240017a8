pbi_test(bus_test
  SOURCES bus_test.cpp reflect_test.cpp type_support_test.cpp config_test.cpp
  DEPS pbi::bus pbi_test_support)
target_compile_definitions(bus_test PRIVATE PBI_IDL_FILE="${PROJECT_SOURCE_DIR}/idl/pbi.idl")
