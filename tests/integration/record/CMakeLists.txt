# pbi record / replay / record info over DDS, each in its own process.
pbi_executable(pbi-test-record-pub SOURCES record_pub.cpp DEPS pbi::bus pbi::app)
pbi_test(record_process_test SOURCES record_process_test.cpp DEPS pbi_test_support pbi::record LABELS integration TIMEOUT 120)
add_dependencies(record_process_test pbi-test-record-pub pbi)
# Our files read by @mcap/core (npm), the reference implementation's TypeScript reader.
pbi_test(record_mcap_js_test SOURCES mcap_js_test.cpp DEPS pbi_test_support pbi::record LABELS integration TIMEOUT 240)
target_compile_definitions(record_mcap_js_test PRIVATE PBI_RECORD_JS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/js")
