# tests/unit/<lib>, tests/integration[/<part>], tests/e2e[/<part>] and tests/bench/<name>:
# each folder is added
# when it has a CMakeLists.txt. Fixtures live in tests/fixtures and are found through
# PBI_FIXTURES.
set(PBI_FIXTURES ${CMAKE_CURRENT_SOURCE_DIR}/fixtures)
add_subdirectory(support)
# pbi_targets_exist(VAR TARGET...): VAR is ON when every target is in this build (PBI_SKIP
# may leave some out), so that a test starting those executables is added only then.
function(pbi_targets_exist var)
  set(all ON)
  foreach(t ${ARGN})
    if(NOT TARGET ${t})
      set(all OFF)
    endif()
  endforeach()
  set(${var} ${all} PARENT_SCOPE)
endfunction()
file(GLOB pbi_test_dirs LIST_DIRECTORIES true
  ${CMAKE_CURRENT_SOURCE_DIR}/unit/* ${CMAKE_CURRENT_SOURCE_DIR}/integration
  ${CMAKE_CURRENT_SOURCE_DIR}/integration/* ${CMAKE_CURRENT_SOURCE_DIR}/e2e
  ${CMAKE_CURRENT_SOURCE_DIR}/e2e/* ${CMAKE_CURRENT_SOURCE_DIR}/bench/*)
foreach(dir ${pbi_test_dirs})
  get_filename_component(name ${dir} NAME)
  if(EXISTS ${dir}/CMakeLists.txt AND NOT name IN_LIST PBI_SKIP)
    add_subdirectory(${dir})
  endif()
endforeach()
# tests/fuzz: the fuzz harnesses' regression test; with -DPBI_FUZZ=ON (clang) the
# libFuzzer executables too (tests/fuzz/README.md).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/CMakeLists.txt AND NOT fuzz IN_LIST PBI_SKIP)
  add_subdirectory(fuzz)
endif()
