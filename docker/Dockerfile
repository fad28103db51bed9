# svc in two stages: a build stage with the toolchain, a slim runtime with the programs.
# Both install their packages with scripts/install-deps.sh, the same script the README and CI
# use, so the image cannot drift from a developer's machine.
#   docker build -f docker/Dockerfile -t svc .
FROM debian:12 AS build
WORKDIR /src
COPY scripts/install-deps.sh scripts/install-deps.sh
RUN bash scripts/install-deps.sh build && rm -rf /var/lib/apt/lists/*
COPY . .
RUN SVC_BUILD_DIR=/build bash scripts/build.sh -DSVC_BUILD_TESTS=OFF -DSVC_BUILD_BENCH=OFF \
 && cmake --install /build --prefix /opt/svc \
 && cp -r /build/python /opt/svc/python

FROM debian:12-slim AS runtime
COPY scripts/install-deps.sh /tmp/install-deps.sh
RUN bash /tmp/install-deps.sh runtime && rm -rf /var/lib/apt/lists/* /tmp/install-deps.sh
COPY --from=build /opt/svc /opt/svc
COPY scripts/compare_agents /opt/svc/bin/compare_agents
COPY scripts/compare /opt/svc/bin/compare
ENV PATH=/opt/svc/bin:$PATH \
    PYTHONPATH=/opt/svc/python
RUN useradd --system --no-create-home svc
USER svc
WORKDIR /work
EXPOSE 5555
# Loopback by default, as everywhere: a container that should be reached names its address
# (see compose.yaml).
CMD ["svc-server"]
