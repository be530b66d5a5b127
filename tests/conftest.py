"""Shared fixtures: preset vehicles and still, constant-density water."""

import pytest
from browser_harness import browser  # noqa: F401 - the service tests' fixtures
from postgres_harness import postgres  # noqa: F401
from server_harness import databases, gs, http, server  # noqa: F401

import sim_core


@pytest.fixture(scope="session")
def slocum() -> sim_core.Vehicle:
    return sim_core.load_vehicle("slocum")


@pytest.fixture(scope="session")
def still_water() -> sim_core.Environment:
    return sim_core.Environment.constant(1025.0)
