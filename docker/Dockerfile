# gps-sumo on CPU: SUMO 1.28 (eclipse-sumo/libsumo wheels), CPU torch 2.13.0, the gps-sumo CLI.
# Build from the repository root:   docker build -f docker/Dockerfile -t gps-sumo .
# See docker/README.md for running it.
FROM python:3.11-slim

ENV PYTHONDONTWRITEBYTECODE=1 \
    PYTHONUNBUFFERED=1 \
    PIP_NO_CACHE_DIR=1 \
    PIP_DISABLE_PIP_VERSION_CHECK=1 \
    MPLCONFIGDIR=/tmp/matplotlib \
    GPS_SUMO_NETS=/app/sumo_nets

# Shared libraries the SUMO wheels (libsumo, netconvert) link against.
RUN apt-get update \
    && apt-get install -y --no-install-recommends \
        libgl1 libx11-6 libxext6 libxrender1 libexpat1 libatomic1 \
    && rm -rf /var/lib/apt/lists/*

# The CPU build of torch first, from PyTorch's index, so `pip install .` finds torch==2.13.0
# satisfied and never pulls the CUDA wheel.
RUN pip install torch==2.13.0 --index-url https://download.pytorch.org/whl/cpu

WORKDIR /app
COPY pyproject.toml README.md ./
COPY gps_sumo ./gps_sumo
COPY sumo_nets ./sumo_nets
# A non-editable install does not carry sumo_nets/: GPS_SUMO_NETS (above) points at the copy.
# Build the nets once now (checks netconvert and libsumo); writable so that scenario overrides
# that change the net can build theirs at run time under any --user.
RUN pip install . \
    && gps-sumo build-nets \
    && chmod -R a+rwX /app/sumo_nets

ENTRYPOINT ["gps-sumo"]
CMD ["--help"]
