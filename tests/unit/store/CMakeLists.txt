# common/store: the library file format, atomic replacement, and kill -9 during saves.
pbi_executable(pbi-store-saver SOURCES saver.cpp DEPS pbi::store)
pbi_test(store_test SOURCES store_test.cpp DEPS pbi::store pbi_test_support LABELS unit TIMEOUT 300)
add_dependencies(store_test pbi-store-saver)
