pbi_test(bus_test
  SOURCES bus_test.cpp reflect_test.cpp type_support_test.cpp config_test.cpp match_board_test.cpp readme_qos_test.cpp
  DEPS pbi::bus pbi::bus_idl pbi_test_support)
target_compile_definitions(bus_test PRIVATE PBI_IDL_FILE="${PROJECT_SOURCE_DIR}/idl/pbi.idl"
  PBI_ROBOT_README="${PROJECT_SOURCE_DIR}/services/robot/README.md")
# match_board_test.cpp tests the bus's private readiness board (common/bus/src).
target_include_directories(bus_test PRIVATE ${PROJECT_SOURCE_DIR}/common/bus/src)
