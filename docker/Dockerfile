# One image for every PBI service: Debian 12 with PBI's packages and a Release build.
# A container runs one service, e.g. `pbi-robot --config deploy/robot.yaml`; they find
# each other over DDS (same PBI_DOMAIN and PBI_PARTITION).
#   podman build --pull=never -t pbi -f docker/Dockerfile .     (see RECIPES: no registry here)
FROM debian:bookworm
ENV DEBIAN_FRONTEND=noninteractive
WORKDIR /opt/pbi
# Packages first, so that the layer is reused while only the sources change.
COPY deploy/debian-packages.txt deploy/install-deps.sh deploy/
RUN deploy/install-deps.sh && rm -rf /var/lib/apt/lists/*
COPY . .
RUN rm -rf build build-* && deploy/build.sh && \
    install -m 755 build/bin/pbi* /usr/local/bin/ && \
    rm -rf build/*/CMakeFiles
ENV PBI_DOMAIN=0 PBI_PARTITION=pbi
CMD ["pbi", "up", "deploy/embedded.launch"]
