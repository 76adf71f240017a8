# pbi-bench-soak: tests/soak.sh from the built tree, so that `pbi bench soak` runs it (long:
# every integration and end-to-end test 5 times on each vendor; not part of the suite).
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/pbi-bench-soak.in ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/pbi-bench-soak
               FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE
               @ONLY)
