# The main job with DDS-Security (deploy/dds/secure/README.md): deploy/embedded.launch with
# every service under its own certificate and permissions from a lab PKI made by
#   deploy/dds/secure/make-lab-pki.sh DIR
# Run it with that DIR in PBI_SECURE_DIR:
#   PBI_SECURE_DIR=$HOME/pbi-pki build/bin/pbi up deploy/secure.launch
# Each line sets both vendors' variables; the build's vendor reads its own. Everything goes
# over UDP (no shared memory), encrypted; a participant without a certificate of the lab CA
# sees nothing.
restart FASTRTPS_DEFAULT_PROFILES_FILE=${PBI_SECURE_DIR}/fastdds/robot.xml CYCLONEDDS_URI=file://${PBI_SECURE_DIR}/cyclone/robot.xml pbi-robot --config deploy/robot.yaml
restart FASTRTPS_DEFAULT_PROFILES_FILE=${PBI_SECURE_DIR}/fastdds/gesture.xml CYCLONEDDS_URI=file://${PBI_SECURE_DIR}/cyclone/gesture.xml pbi-gesture --config deploy/gesture.yaml
restart FASTRTPS_DEFAULT_PROFILES_FILE=${PBI_SECURE_DIR}/fastdds/speech.xml CYCLONEDDS_URI=file://${PBI_SECURE_DIR}/cyclone/speech.xml pbi-speech --config deploy/speech.yaml
restart FASTRTPS_DEFAULT_PROFILES_FILE=${PBI_SECURE_DIR}/fastdds/interpret.xml CYCLONEDDS_URI=file://${PBI_SECURE_DIR}/cyclone/interpret.xml pbi-interpret --config deploy/interpret.yaml
restart FASTRTPS_DEFAULT_PROFILES_FILE=${PBI_SECURE_DIR}/fastdds/arbiter.xml CYCLONEDDS_URI=file://${PBI_SECURE_DIR}/cyclone/arbiter.xml pbi-arbiter --config deploy/arbiter.yaml
restart FASTRTPS_DEFAULT_PROFILES_FILE=${PBI_SECURE_DIR}/fastdds/display.xml CYCLONEDDS_URI=file://${PBI_SECURE_DIR}/cyclone/display.xml pbi-display --config deploy/display.yaml
FASTRTPS_DEFAULT_PROFILES_FILE=${PBI_SECURE_DIR}/fastdds/user.xml CYCLONEDDS_URI=file://${PBI_SECURE_DIR}/cyclone/user.xml pbi-user --config deploy/user.yaml --stay
