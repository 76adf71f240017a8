# Unit tests of common/hmm. GHMM (libghmm-dev) is the independent cross-check.
find_library(GHMM_LIBRARY ghmm REQUIRED)
find_path(GHMM_INCLUDE_DIR ghmm/smodel.h REQUIRED)
add_library(pbi_hmm_ghmm_bridge STATIC ghmm_bridge.cpp)
target_include_directories(pbi_hmm_ghmm_bridge PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${GHMM_INCLUDE_DIR})
target_link_libraries(pbi_hmm_ghmm_bridge PUBLIC pbi::hmm ${GHMM_LIBRARY})

pbi_test(hmm_test
  SOURCES
    model_test.cpp
    chain_test.cpp
    train_test.cpp
    ghmm_test.cpp
    recognizer_test.cpp
    score_test.cpp
    io_test.cpp
    mllr_test.cpp
    uea_ts_test.cpp
    features_test.cpp
    isolated_test.cpp
    natops_dtw_test.cpp
  DEPS pbi::hmm pbi_hmm_ghmm_bridge)
# NATOPS beside the repository (skipped when absent, failing in CI: tests/support/capability.hpp).
target_compile_definitions(hmm_test PRIVATE PBI_NATOPS_DIR="${PROJECT_SOURCE_DIR}/../shared/data/natops")
target_include_directories(hmm_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)

# The `pbi model` verbs (pbi::cli_verbs, services/cli/model_verbs.cpp), end to end on a generated dataset.
pbi_test(hmm_model_verbs_test SOURCES model_verbs_test.cpp model_verbs_ts_test.cpp DEPS pbi::cli_verbs)
