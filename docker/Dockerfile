# wellclear in one image: every executable in /usr/local/bin, the shipped
# configuration under /etc/wellclear, the service chosen by the first
# argument (docker/entrypoint.sh).
#
#   tests/docker/base-image.sh        # debian:bookworm-slim without a registry
#   docker build -f docker/Dockerfile -t wellclear .
#   docker run --rm wellclear sim run /etc/wellclear/scenarios/paper_converging.textproto
#
# Layers are ordered for the cache: packages first, then the sources the
# build reads (not docs/ or tests/), so editing a README rebuilds nothing.

# ---- build: the -dev packages and the release preset, tests and benchmarks off
FROM debian:bookworm-slim AS build
COPY deploy/install-deps.sh /src/deploy/install-deps.sh
RUN bash /src/deploy/install-deps.sh --build && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY CMakeLists.txt CMakePresets.json ./
COPY idl idl
COPY libs libs
COPY services services
# The release preset without -g: debug information would be stripped from
# the image anyway, and leaving it out makes the compile on 2 cores shorter.
RUN cmake --preset release -DWELLCLEAR_BUILD_TESTS=OFF -DWELLCLEAR_BUILD_BENCHMARKS=OFF \
      "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -DNDEBUG" "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O2 -DNDEBUG" >/dev/null \
 && cmake --build --preset release -j "$(nproc)" \
 && mkdir /out && cp build/release/bin/wellclear-* /out/ && strip --strip-unneeded /out/*

# ---- runtime: only the shared libraries the executables link
FROM debian:bookworm-slim
# Debian's runtime packages of the build's -dev packages (ldd + dpkg -S);
# the ldd check below fails the build when a new dependency is missing here.
RUN apt-get update -q \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
      libddsc0debian libprotobuf32 libspdlog1.10 libgeographiclib23 \
      libcpp-httplib0.11 libssl3 libsqlite3-0 libzstd1 \
 && rm -rf /var/lib/apt/lists/*
RUN useradd --system --uid 10001 --user-group --create-home --home-dir /var/lib/wellclear \
      --shell /usr/sbin/nologin wellclear \
 && install -d -o wellclear -g wellclear /var/lib/wellclear/recordings /var/lib/wellclear/history
COPY deploy/configs /etc/wellclear/configs
COPY deploy/scenarios /etc/wellclear/scenarios
COPY deploy/cyclonedds /etc/wellclear/cyclonedds
COPY docker/entrypoint.sh /usr/local/bin/wellclear-entrypoint
COPY docker/healthcheck.sh /usr/local/bin/wellclear-healthcheck
COPY docker/missions.sh /usr/local/bin/wellclear-missions
COPY docker/verdict.sh /usr/local/bin/wellclear-verdict
COPY --from=build /out/ /usr/local/bin/
RUN if ldd /usr/local/bin/wellclear-* | grep 'not found'; then \
      echo 'runtime stage: add the package of the library above' >&2; exit 1; fi
# Inside compose every participant uses the compose network's configuration;
# override CYCLONEDDS_URI for anything else.
ENV CYCLONEDDS_URI=file:///etc/wellclear/cyclonedds/compose.xml
USER wellclear
WORKDIR /var/lib/wellclear
ENTRYPOINT ["/usr/local/bin/wellclear-entrypoint"]
CMD ["help"]
