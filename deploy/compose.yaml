# The lab deployment: one container per service from the image of docker/Dockerfile, on
# one network, discovering each other over DDS (UDP multicast, deploy/dds/fastdds-udp.xml).
# The GUI is published on the host's port 8080, the Foxglove bridge on 8765, the program library lives on a volume.
#   podman build --pull=never -t pbi -f docker/Dockerfile .   &&  podman-compose -f deploy/compose.yaml up
#   docker build -t pbi -f docker/Dockerfile .                 &&  docker compose -f deploy/compose.yaml up
# The `user` service is the simulated person of scenario 1; leave it out for a real one:
#   docker compose -f deploy/compose.yaml up robot gesture speech interpret arbiter display foxglove
x-pbi: &pbi
  image: localhost/pbi:latest
  environment:
    PBI_DOMAIN: "0"
    PBI_PARTITION: pbi
    FASTRTPS_DEFAULT_PROFILES_FILE: /opt/pbi/deploy/dds/fastdds-udp.xml
  restart: on-failure
services:
  robot:
    <<: *pbi
    command: [pbi-robot, --config, deploy/robot.yaml]
  gesture:
    <<: *pbi
    command: [pbi-gesture, --config, deploy/gesture.yaml]
  speech:
    <<: *pbi
    command: [pbi-speech, --config, deploy/speech.yaml]
  interpret:
    <<: *pbi
    command: [pbi-interpret, --config, deploy/interpret.yaml, --library, /var/lib/pbi/programs.pb]
    volumes:
      - library:/var/lib/pbi
  arbiter:
    <<: *pbi
    command: [pbi-arbiter, --config, deploy/arbiter.yaml]
  display:
    <<: *pbi
    command: [pbi-display, --config, deploy/display.yaml, --address, 0.0.0.0]
    ports:
      - "8080:8080"
  foxglove:
    <<: *pbi
    command: [pbi-foxglove, --config, deploy/foxglove.yaml, --address, 0.0.0.0]
    ports:
      - "8765:8765"
  user:
    <<: *pbi
    command: [pbi-user, --config, deploy/user.yaml, --stay]
    restart: "no"
volumes:
  library: {}
