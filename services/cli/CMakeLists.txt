# pbi: the command line tool.
set(cli_sources main.cpp topic_table.cpp topic_verbs.cpp bench_verbs.cpp up_verb.cpp)
set(cli_deps pbi::bus pbi::app CLI11::CLI11)
# `pbi model` verbs come with the HMM toolkit (common/hmm).
if(TARGET pbi_hmm AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/model_verbs.cpp)
  list(APPEND cli_sources model_verbs.cpp)
  list(APPEND cli_deps pbi::hmm)
  set(have_model_verbs ON)
endif()
pbi_executable(pbi SOURCES ${cli_sources} DEPS ${cli_deps})
if(have_model_verbs)
  target_compile_definitions(pbi PRIVATE PBI_HAVE_MODEL_VERBS)
endif()
