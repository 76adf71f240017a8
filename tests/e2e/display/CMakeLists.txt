# Browser tests of pbi-display: real headless chromium (Debian) driven by playwright-core
# (npm, js/) against pbi-display, pbi-robot and pbi-arbiter in their own partition.
if(TARGET pbi-display AND TARGET pbi-robot AND TARGET pbi-arbiter)
  pbi_test(display_browser_test SOURCES browser_test.cpp DEPS pbi_test_support pbi::bus LABELS e2e TIMEOUT 300)
  target_compile_definitions(display_browser_test PRIVATE PBI_DISPLAY_JS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/js"
                             PBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(display_browser_test pbi-display pbi-robot pbi-arbiter)
  # The editor's program in the library, through the library's writer and `pbi program list`.
  if(TARGET pbi-interpret AND TARGET pbi)
    add_dependencies(display_browser_test pbi-interpret pbi)
  endif()
endif()
