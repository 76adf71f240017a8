# Issue 15: DDS-Security end to end. A lab PKI (deploy/dds/secure/make-lab-pki.sh) in a
# temporary directory; pbi-robot and pbi-arbiter with their certificates; `pbi topic`
# as the other participants (operator, no certificate, a certificate without the
# permission); a tcpdump capture for the wire (root only, skipped otherwise).
pbi_targets_exist(have_all pbi pbi-robot pbi-arbiter)
if(have_all)
  pbi_test(security_test SOURCES security_test.cpp DEPS pbi_test_support LABELS e2e TIMEOUT 240)
  target_compile_definitions(security_test PRIVATE PBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PBI_DDS_VENDOR="${PBI_DDS}")
  add_dependencies(security_test pbi pbi-robot pbi-arbiter)
endif()

# Thesis scenario 1 under deploy/secure.launch, every service with its own identity from a
# lab PKI in a temporary directory: it ends as tests/e2e/scenario1 checks it
# (scenario1_checks.hpp), and a participant without a certificate cannot move the robot.
# Only when every service secure.launch starts is in the build (PBI_SKIP).
set(secure_launch_services pbi-robot pbi-gesture pbi-speech pbi-interpret pbi-arbiter pbi-display pbi-user)
pbi_targets_exist(secure_launch_have_all pbi pbi_store ${secure_launch_services})
if(secure_launch_have_all)
  pbi_test(secure_launch_test SOURCES secure_launch_test.cpp DEPS pbi_test_support pbi::bus pbi::store LABELS e2e TIMEOUT 420)
  target_compile_definitions(secure_launch_test PRIVATE PBI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # scenario1_checks.hpp and e2e_run.hpp: the checks it shares with tests/e2e/scenario1
  target_include_directories(secure_launch_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../scenario1)
  add_dependencies(secure_launch_test pbi ${secure_launch_services})
endif()
