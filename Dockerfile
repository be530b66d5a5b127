# Glide Station server / worker image
FROM python:3.11-slim
WORKDIR /app
COPY pyproject.toml README.md ./
COPY sim_core sim_core
COPY missions missions
COPY server server
COPY web web
# compile the numeric core once at build time, into the image's cache
ENV NUMBA_CACHE_DIR=/app/.numba-cache
RUN pip install --no-cache-dir -e . && glidestation demo > /dev/null
# the server (8000); Dask scheduler (8786, dashboard 8787) and workers run from the same image
# with the entrypoint set to dask (see docker-compose.yml)
EXPOSE 8000 8786 8787
ENTRYPOINT ["glidestation"]
# inside a container the service listens on all its interfaces; publish the port explicitly
CMD ["serve", "--host", "0.0.0.0", "--port", "8000"]
