# PBI's images: one build stage (Debian 12 with PBI's build packages, a Release build of
# the services and the pbi tool) and one small runtime image holding them with only the
# shared libraries they link and the data they read (speech model, flite, sox). A
# container runs one service, e.g. `pbi-robot --config deploy/robot.yaml`; they find each
# other over DDS (same PBI_DOMAIN and PBI_PARTITION). deploy/compose.yaml runs them.
#   podman build --pull=never -t pbi -f docker/Dockerfile .     (RECIPES: no registry here)
#   docker build -t pbi -f docker/Dockerfile .                  (a lab with Docker)
# PBI_BINARIES: the image the runtime stage takes /build/bin and /build/runtime-packages.txt
# from: the build stage below, or an image holding a tree built outside (deploy/compose-test.sh
# --prebuilt, which CI runs: the runtime image in minutes instead of a whole build).
ARG PBI_BINARIES=build
FROM debian:bookworm AS build
ENV DEBIAN_FRONTEND=noninteractive
WORKDIR /src
# Packages first, so that the layer is reused while only the sources change.
COPY deploy/debian-packages.txt deploy/install-deps.sh deploy/
RUN deploy/install-deps.sh && rm -rf /var/lib/apt/lists/*
COPY . .
# Parallel compile jobs (empty: one per CPU), e.g. --build-arg PBI_JOBS=1 on a shared
# machine; declared here so that the package layer above stays cached.
ARG PBI_JOBS=
# npm ci for the GUI's front end (the install script finds its package-lock.json), then the
# services without tests or benchmarks. Behind a TLS-inspecting proxy, mount the host's CA
# bundle for the build: `podman build -v /etc/ssl/certs:/etc/ssl/host-certs:ro ...`.
RUN if [ -f /etc/ssl/host-certs/ca-certificates.crt ]; then \
      export NODE_EXTRA_CA_CERTS=/etc/ssl/host-certs/ca-certificates.crt; fi && \
    deploy/install-deps.sh && \
    cmake -S . -B /build -G Ninja -DCMAKE_BUILD_TYPE=Release -DPBI_BUILD_TESTS=OFF >/dev/null && \
    cmake --build /build -j "${PBI_JOBS:-$(nproc)}" && \
    docker/runtime-packages.sh /build/bin > /build/runtime-packages.txt

FROM ${PBI_BINARIES} AS binaries

FROM debian:bookworm AS runtime
ENV DEBIAN_FRONTEND=noninteractive
COPY --from=binaries /build/runtime-packages.txt /tmp/
# The libraries the binaries link, plus what they read or run: the speech model
# (pbi-speech), flite and sox (pbi-user's voice).
RUN apt-get update -qq && \
    apt-get install -y -qq --no-install-recommends $(cat /tmp/runtime-packages.txt) \
        pocketsphinx-en-us flite sox >/dev/null && \
    rm -rf /var/lib/apt/lists/* /tmp/runtime-packages.txt
COPY --from=binaries /build/bin/ /usr/local/bin/
COPY deploy/ /opt/pbi/deploy/
WORKDIR /opt/pbi
ENV PBI_DOMAIN=0 PBI_PARTITION=pbi
CMD ["pbi", "up", "deploy/embedded.launch"]
