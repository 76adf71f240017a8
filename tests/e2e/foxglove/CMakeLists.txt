# pbi-foxglove against Foxglove's own client and decoders (js/, npm: @foxglove/ws-protocol,
# @foxglove/omgidl-*, @foxglove/schemas with ajv), beside pbi-robot, pbi-arbiter and
# `pbi topic echo` in their own partition.
include(${CMAKE_CURRENT_SOURCE_DIR}/../e2e_test.cmake)
pbi_e2e_test(foxglove_e2e_test SOURCES foxglove_test.cpp RUNS pbi pbi-robot pbi-arbiter pbi-foxglove TIMEOUT 240)
if(TARGET foxglove_e2e_test)
  target_compile_definitions(foxglove_e2e_test PRIVATE PBI_FOXGLOVE_JS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/js")
endif()
