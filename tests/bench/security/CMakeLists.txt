# pbi-bench-secure-handshakes: tests/bench/security/secure_handshakes.sh with this build's
# pbi, so that `pbi bench secure-handshakes` runs it (a few minutes; not part of the suite).
set(PBI_BENCH_BIN_DIR ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/pbi-bench-secure-handshakes.in
               ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/pbi-bench-secure-handshakes
               FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE
               @ONLY)
