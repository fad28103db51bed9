# svc in three stages: a build stage with the toolchain; `server`, a slim image with
# svc-server alone (what users scale out by the dozen); and `runtime` on top of it, with the
# agents, the comparison and the Python client. Every stage installs its packages with
# scripts/install-deps.sh, the same script the README and CI use, so no image can drift from
# a developer's machine.
#   docker build -f docker/Dockerfile --target server -t svc-server .   # the server alone
#   docker build -f docker/Dockerfile -t svc .                          # everything
# scripts/container-check.sh builds both here (buildah) and runs them; the README quotes it.
FROM debian:12 AS build
WORKDIR /src
COPY scripts/install-deps.sh scripts/install-deps.sh
RUN bash scripts/install-deps.sh build && rm -rf /var/lib/apt/lists/*
COPY . .
# The agents for x86-64-v3 (AVX2, FMA) by decision, not -march=native: the image must run on
# any x86-64 machine with AVX2, whatever CPU built it. The server and client need no such
# flags and are built for baseline x86-64.
RUN SVC_BUILD_DIR=/build bash scripts/build.sh -DSVC_BUILD_TESTS=OFF -DSVC_BUILD_BENCH=OFF \
      -DSVC_AGENT_ARCH=x86-64-v3 \
 && cmake --install /build --prefix /opt/svc \
 && cp -r /build/python /opt/svc/python

FROM debian:12-slim AS server
# apt-get clean: the downloaded packages would otherwise stay in the image's layer.
COPY scripts/install-deps.sh /tmp/install-deps.sh
RUN bash /tmp/install-deps.sh server && apt-get clean \
 && rm -rf /var/lib/apt/lists/* /tmp/install-deps.sh
COPY --from=build /opt/svc/bin/svc-server /opt/svc/bin/svc-server
ENV PATH=/opt/svc/bin:$PATH
RUN useradd --system --no-create-home svc
USER svc
WORKDIR /work
EXPOSE 5555
# Loopback by default, as everywhere: a container that should be reached names its address
# (see compose.yaml).
CMD ["svc-server"]

FROM server AS runtime
USER root
COPY scripts/install-deps.sh /tmp/install-deps.sh
RUN bash /tmp/install-deps.sh runtime && apt-get clean \
 && rm -rf /var/lib/apt/lists/* /tmp/install-deps.sh
COPY --from=build /opt/svc /opt/svc
COPY scripts/compare_agents /opt/svc/bin/compare_agents
COPY scripts/compare /opt/svc/bin/compare
ENV PYTHONPATH=/opt/svc/python
USER svc
CMD ["svc-server"]
