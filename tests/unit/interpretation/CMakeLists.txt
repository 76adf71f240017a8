# common/interpretation: the semantics database, fusion, addressing, programming mode, the library keeper.
pbi_test(interpretation_test SOURCES semantics_test.cpp interpreter_test.cpp library_keeper_test.cpp
  DEPS pbi::interpretation pbi_test_support LABELS unit)
target_compile_definitions(interpretation_test PRIVATE PBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
