# gps-sumo on CPU: SUMO 1.28 (eclipse-sumo/libsumo wheels), CPU torch 2.13.0, the gps-sumo CLI.
# Build from the repository root:   docker build -f docker/Dockerfile -t gps-sumo .
# (docker/smoke.sh builds it without a registry and runs a short training in it.)
# Two stages: the virtual environment is built in the first and copied into a slim second one,
# so no build folder, pip cache or egg-info stays in the image; the SUMO wheels' duplicated
# bundled libraries become symlinks (docker/dedupe_libs.py).

FROM python:3.11-slim AS build
ENV PIP_NO_CACHE_DIR=1 PIP_DISABLE_PIP_VERSION_CHECK=1
RUN python3 -m venv /opt/venv
# A local torch wheel in docker/wheels/ (smoke.sh puts one there) is used when present; else the
# CPU build from PyTorch's index, so `pip install` never pulls the multi-GB CUDA wheel.
# docker/certs/ca-certificates.crt, when present, is the CA bundle pip must trust (a proxy).
COPY docker/wheels/ /wheels/
COPY docker/certs/ /certs/
ENV PIP_CERT=/certs/ca-certificates.crt
RUN [ -s "$PIP_CERT" ] || cp /etc/ssl/certs/ca-certificates.crt "$PIP_CERT"; \
    if ls /wheels/torch-2.13.0*.whl >/dev/null 2>&1; then \
        /opt/venv/bin/pip install /wheels/torch-2.13.0*.whl; \
    else \
        /opt/venv/bin/pip install torch==2.13.0 --index-url https://download.pytorch.org/whl/cpu; \
    fi
COPY pyproject.toml README.md /src/
COPY gps_sumo /src/gps_sumo
COPY docker/dedupe_libs.py /src/
RUN /opt/venv/bin/pip install /src \
    && /opt/venv/bin/python /src/dedupe_libs.py /opt/venv/lib/python3.11/site-packages \
    && find /opt/venv -name __pycache__ -prune -exec rm -rf {} +

FROM python:3.11-slim
ENV PYTHONDONTWRITEBYTECODE=1 \
    PYTHONUNBUFFERED=1 \
    MPLCONFIGDIR=/tmp/matplotlib \
    GPS_SUMO_NETS=/app/sumo_nets \
    PATH=/opt/venv/bin:$PATH
# What libsumo and netconvert link (ldd): X11 client libraries, expat, libatomic and libGL.so.1.
# libGL comes from the glvnd packages alone (unpacked, not installed): nothing here opens a GL
# context, so Mesa and LLVM (~350 MB, what `apt-get install libgl1` pulls in) are not needed.
RUN apt-get update \
    && apt-get install -y --no-install-recommends libx11-6 libxext6 libxrender1 libexpat1 \
        libatomic1 \
    && cd /tmp && apt-get download libgl1 libglvnd0 libglx0 \
    && for deb in /tmp/*.deb; do dpkg-deb -x "$deb" /; done \
    && rm -rf /tmp/*.deb /var/lib/apt/lists/* /var/cache/apt/*
COPY --from=build /opt/venv /opt/venv
WORKDIR /app
COPY sumo_nets ./sumo_nets
# Build the nets once now (checks netconvert and libsumo); writable so that scenario overrides
# that change the net can build theirs at run time under any --user.
RUN gps-sumo build-nets && chmod -R a+rwX /app/sumo_nets

ENTRYPOINT ["gps-sumo"]
CMD ["--help"]
