# syntax=docker/dockerfile:1
# MSL ball perception: build stage (Debian 12 -dev packages, CMake + Ninja) and a slim runtime stage with only the
# shared libraries our executables need, the executables and config/. Build from the repository root:
#   docker build -f docker/Dockerfile -t msl-perception .        (or: docker compose -f docker/compose.yaml build)
# The build context is filtered by docker/Dockerfile.dockerignore (BuildKit reads <Dockerfile>.dockerignore).
ARG DEBIAN_IMAGE=debian:12

FROM ${DEBIAN_IMAGE} AS build
ARG DEBIAN_FRONTEND=noninteractive
# The list of scripts/setup.sh (keep them in step), less Node.js (only the tests' independent MCAP check uses it).
RUN apt-get update -qq \
 && apt-get install -y -qq --no-install-recommends \
      cmake ninja-build g++ ccache pkg-config git \
      libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools \
      libeigen3-dev libopencv-dev libceres-dev libyaml-cpp-dev libssl-dev \
      libgtest-dev libgmock-dev libbenchmark-dev \
      procps iproute2 \
      cyclonedds-dev cyclonedds-tools zlib1g-dev libzstd-dev liblz4-dev \
 && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY . .
# Release, no sanitizers, no tests/benchmarks: only what the services run.
RUN cmake -S . -B /build -G Ninja -DCMAKE_BUILD_TYPE=Release -DMSL_SANITIZE=OFF -DMSL_BUILD_TESTS=OFF \
 && cmake --build /build -j"$(nproc)"
# Stage what the runtime image gets: every executable of the build (bin/) and config/. Then the Debian packages
# that own the shared libraries those executables load directly (NEEDED entries); apt brings their dependencies.
# Computed, not hand-written, so that it follows the link line (e.g. Ceres' BLAS/LAPACK provider).
RUN mkdir -p /opt/msl/bin \
 && find /build/bin -maxdepth 1 -type f -perm -u+x -exec cp {} /opt/msl/bin/ \; \
 && cp -r /src/config /opt/msl/config \
 && for f in /opt/msl/bin/*; do readelf -d "$f" 2>/dev/null | awk '/NEEDED/ {gsub(/[][]/, "", $5); print $5}'; done \
      | sort -u >/tmp/needed \
 && while read -r lib; do \
      path=$(ldconfig -p | awk -v l="$lib" '$1 == l && /x86-64|AArch64/ {print $NF; exit}'); \
      [ -n "$path" ] || { echo "no path for $lib" >&2; exit 1; }; \
      real=$(readlink -f "$path"); \
      pkg=$(dpkg -S "$real" 2>/dev/null || dpkg -S "${real#/usr}" 2>/dev/null || dpkg -S "$path" 2>/dev/null) \
        || { echo "no package owns $lib ($real)" >&2; exit 1; }; \
      echo "${pkg%%:*}"; \
    done </tmp/needed | sort -u >/opt/msl/runtime-packages.txt \
 && echo "runtime packages:" $(cat /opt/msl/runtime-packages.txt)

FROM ${DEBIAN_IMAGE}-slim AS runtime
ARG DEBIAN_FRONTEND=noninteractive
COPY --from=build /opt/msl/runtime-packages.txt /opt/msl/runtime-packages.txt
# Expected on Debian 12 (amd64): libfastrtps2.9 libfastcdr1 libopencv-{core,imgproc,imgcodecs,videoio}406
# libyaml-cpp0.7 libgoogle-glog0v6 libcholmod3 libcxsparse3 libatlas3-base (or liblapack3/libblas3) zlib1g
# libstdc++6. iproute2 only for looking at the container's network when debugging.
RUN apt-get update -qq \
 && xargs -a /opt/msl/runtime-packages.txt apt-get install -y -qq --no-install-recommends \
 && apt-get install -y -qq --no-install-recommends iproute2 \
 && rm -rf /var/lib/apt/lists/* \
 && useradd --system --uid 10001 --create-home --home-dir /home/msl msl \
 && mkdir -p /out && chown msl /out
COPY --from=build /opt/msl/bin /opt/msl/bin
COPY --from=build /opt/msl/config /opt/msl/config
ENV PATH=/opt/msl/bin:$PATH
# Relative paths in config/ (e.g. config/scenarios/...) resolve from here.
WORKDIR /opt/msl
USER msl
# Every executable links: fail the image build if a library is missing.
RUN for f in /opt/msl/bin/*; do if ldd "$f" | grep -q "not found"; then ldd "$f"; exit 1; fi; done
CMD ["msl_probe_sub", "--help"]
