# Glide Station deployment: the server, a Dask scheduler and workers for ensembles and sweeps,
# and PostgreSQL, each with a health check; data on named volumes.
#   docker compose up -d --build            # server at http://127.0.0.1:8000/api/v1
#   docker compose up -d --scale worker=4   # more Dask workers
# Settings are GLIDESTATION_* variables (server/settings.py). POSTGRES_PASSWORD (environment or
# in .env) sets the database password; the API token is generated into the data volume on first
# start (docker compose logs glidestation shows it once).
services:
  glidestation:
    build: .
    image: glidestation:latest
    command: ["serve", "--host", "0.0.0.0", "--port", "8000"]
    ports:
      - "127.0.0.1:8000:8000"
      # MAVLink: one UDP port per vehicle (docs/mavlink.md)
      - "127.0.0.1:14560-14579:14560-14579/udp"
    environment:
      GLIDESTATION_DATA_DIR: /data
      GLIDESTATION_MAVLINK_HOST: 0.0.0.0
      GLIDESTATION_DATABASE_URL: postgresql://glidestation:${POSTGRES_PASSWORD:-glidestation}@postgres:5432/glidestation
      GLIDESTATION_DASK_SCHEDULER: tcp://scheduler:8786
    depends_on:
      postgres:
        condition: service_healthy
      scheduler:
        condition: service_healthy
    volumes:
      - glidestation-data:/data
    healthcheck:
      test: ["CMD", "python", "-c", "import urllib.request; urllib.request.urlopen('http://127.0.0.1:8000/api/v1/health')"]
      interval: 10s
      timeout: 5s
      retries: 6

  scheduler:
    image: glidestation:latest
    entrypoint: ["dask"]
    command: ["scheduler", "--host", "0.0.0.0", "--port", "8786", "--dashboard-address", ":8787"]
    healthcheck:
      test: ["CMD", "python", "-c", "import urllib.request; urllib.request.urlopen('http://127.0.0.1:8787/health')"]
      interval: 10s
      timeout: 5s
      retries: 6

  # one single-threaded worker process per container (the numeric core holds the GIL); scale
  # with --scale worker=N. The image's numba cache was compiled at build time.
  worker:
    image: glidestation:latest
    entrypoint: ["dask"]
    command: ["worker", "tcp://scheduler:8786", "--nworkers", "1", "--nthreads", "1", "--dashboard-address", ":8789"]
    depends_on:
      scheduler:
        condition: service_healthy
    healthcheck:
      test: ["CMD", "python", "-c", "import urllib.request; urllib.request.urlopen('http://127.0.0.1:8789/health')"]
      interval: 10s
      timeout: 5s
      retries: 6

  postgres:
    image: postgres:16
    environment:
      POSTGRES_DB: glidestation
      POSTGRES_USER: glidestation
      POSTGRES_PASSWORD: ${POSTGRES_PASSWORD:-glidestation}
    volumes:
      - postgres-data:/var/lib/postgresql/data
    healthcheck:
      test: ["CMD", "pg_isready", "-U", "glidestation", "-d", "glidestation"]
      interval: 5s
      timeout: 5s
      retries: 12

volumes:
  glidestation-data:
  postgres-data:
