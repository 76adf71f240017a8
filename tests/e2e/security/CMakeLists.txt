# DDS-Security end to end. A lab PKI (deploy/dds/secure/make-lab-pki.sh) in a
# temporary directory; pbi-robot and pbi-arbiter with their certificates; `pbi topic`
# as the other participants (operator, no certificate, a certificate without the
# permission); a tcpdump capture for the wire (root only, skipped otherwise).
include(${CMAKE_CURRENT_SOURCE_DIR}/../e2e_test.cmake)
pbi_e2e_test(security_test SOURCES security_test.cpp RUNS pbi pbi-robot pbi-arbiter TIMEOUT 240)

# Thesis scenario 1 under deploy/secure.launch, every service with its own identity from a
# lab PKI in a temporary directory: it ends as tests/e2e/scenario1 checks it
# (scenario1_checks.hpp), and a participant without a certificate cannot move the robot.
pbi_e2e_test(secure_launch_test SOURCES secure_launch_test.cpp RUNS ${pbi_scenario_services} pbi-display DEPS pbi::store
             TIMEOUT 420)
