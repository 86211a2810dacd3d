# gps-sumo on CPU: SUMO 1.28 (eclipse-sumo/libsumo wheels), CPU torch 2.13.0, the gps-sumo CLI.
# Build from the repository root:   docker build -f docker/Dockerfile -t gps-sumo .
# (docker/smoke.sh builds it without a registry and runs a short training in it.)
# Two stages: the virtual environment is built in the first and copied into a slim second one,
# so no build folder, pip cache or egg-info stays in the image; the SUMO wheels' duplicated
# bundled libraries become symlinks (docker/dedupe_libs.py).

FROM python:3.11-slim AS build
ENV PIP_NO_CACHE_DIR=1 PIP_DISABLE_PIP_VERSION_CHECK=1
# scripts/install.sh is what scripts/setup.sh (and so CI) runs: one set of install steps.
# A local torch wheel in docker/wheels/ (smoke.sh puts one there) is used when present; else the
# CPU build from PyTorch's index, so `pip install` never pulls the multi-GB CUDA wheel.
# docker/certs/ca-certificates.crt, when present, is the CA bundle pip must trust (a proxy).
# The system libraries are installed here too so that the install's import check runs libsumo;
# torch gets a layer of its own (cached across code changes).
COPY scripts/install.sh /install.sh
COPY docker/wheels/ /wheels/
COPY docker/certs/ /certs/
ENV PIP_CERT=/certs/ca-certificates.crt
RUN [ -s "$PIP_CERT" ] || cp /etc/ssl/certs/ca-certificates.crt "$PIP_CERT"; \
    bash /install.sh system --runtime \
    && bash /install.sh python /opt/venv - --wheels /wheels \
        --torch-index https://download.pytorch.org/whl/cpu
COPY pyproject.toml README.md /src/
COPY gps_sumo /src/gps_sumo
COPY docker/dedupe_libs.py /src/
RUN bash /install.sh python /opt/venv /src --wheels /wheels \
    && /opt/venv/bin/python /src/dedupe_libs.py /opt/venv/lib/python3.11/site-packages \
    && find /opt/venv -name __pycache__ -prune -exec rm -rf {} +

FROM python:3.11-slim
ENV PYTHONDONTWRITEBYTECODE=1 \
    PYTHONUNBUFFERED=1 \
    MPLCONFIGDIR=/tmp/matplotlib \
    GPS_SUMO_NETS=/app/sumo_nets \
    PATH=/opt/venv/bin:$PATH
# What libsumo and netconvert link (ldd): X11 client libraries, expat, libatomic and libGL.so.1,
# libGL from the glvnd packages alone (scripts/install.sh system --runtime): nothing here opens a
# GL context, so Mesa and LLVM (~350 MB, what `apt-get install libgl1` pulls in) are not needed.
COPY scripts/install.sh /tmp/install.sh
RUN bash /tmp/install.sh system --runtime && rm /tmp/install.sh
COPY --from=build /opt/venv /opt/venv
WORKDIR /app
COPY sumo_nets ./sumo_nets
# Build the nets once now (checks netconvert and libsumo); writable so that scenario overrides
# that change the net can build theirs at run time under any --user.
RUN gps-sumo build-nets && chmod -R a+rwX /app/sumo_nets

ENTRYPOINT ["gps-sumo"]
CMD ["--help"]
