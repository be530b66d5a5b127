#!/usr/bin/env bash
# Install Glide Station with its test tools into .venv, lint, and run the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
# Debian packages the tests use for real: Chromium (browser tests) and a PostgreSQL server
if ! command -v chromium >/dev/null || ! ls /usr/lib/postgresql/*/bin/pg_ctl >/dev/null 2>&1; then
    sudo=""
    [ "$(id -u)" -eq 0 ] || sudo=sudo
    $sudo apt-get update -q
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q chromium postgresql
fi
python3 -m venv .venv
.venv/bin/pip install --quiet --disable-pip-version-check -e '.[test]'
# MAVProxy as a real ground station in the tests; without its GUI and map extras (vtk, opencv:
# some 650 MB), which a command-line MAVProxy does not load
.venv/bin/pip install --quiet --disable-pip-version-check --no-deps mavproxy==1.8.75
.venv/bin/ruff check .
.venv/bin/ruff format --check .
exec .venv/bin/pytest "$@"
