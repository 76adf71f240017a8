# Issue 15: DDS-Security end to end. A lab PKI (deploy/dds/secure/make-lab-pki.sh) in a
# temporary directory; pbi-robot and pbi-arbiter with their certificates; `pbi topic`
# as the other participants (operator, no certificate, a certificate without the
# permission); a tcpdump capture for the wire (root only, skipped otherwise).
set(have_all ON)
foreach(t pbi pbi-robot pbi-arbiter)
  if(NOT TARGET ${t})
    set(have_all OFF)
  endif()
endforeach()
if(have_all)
  pbi_test(security_test SOURCES security_test.cpp DEPS pbi_test_support LABELS e2e TIMEOUT 240)
  target_compile_definitions(security_test PRIVATE PBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PBI_DDS_VENDOR="${PBI_DDS}")
  add_dependencies(security_test pbi pbi-robot pbi-arbiter)
endif()
