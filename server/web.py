"""The planner page: the files of ``web/`` served at ``/`` next to the API.

The page is plain ES modules, so serving the directory is all it takes (no build step). The
mount goes last in ``create_app`` and never matches the API prefix, so the routes keep their own
404 and 405 answers (problem details) for paths and methods they do not have.
"""

from __future__ import annotations

from pathlib import Path

from fastapi import FastAPI
from starlette.responses import Response
from starlette.routing import Match, Mount
from starlette.staticfiles import StaticFiles
from starlette.types import Scope

from .routes import API_PREFIX

# the checkout the package is installed from (``pip install -e .``) holds web/ beside server/
WEB_DIR = Path(__file__).resolve().parent.parent / "web"


class WebFiles(StaticFiles):
    """The page's files, revalidated on each load: the modules change with the checkout, and a
    stale mix of old and new modules would not run."""

    async def get_response(self, path: str, scope: Scope) -> Response:
        response = await super().get_response(path, scope)
        response.headers.setdefault("Cache-Control", "no-cache")
        return response


class WebMount(Mount):
    """A mount at ``/`` that leaves the API prefix (and every WebSocket) to the routes."""

    def matches(self, scope: Scope) -> tuple[Match, Scope]:
        path = scope.get("path", "")
        if scope["type"] != "http" or path == API_PREFIX or path.startswith(f"{API_PREFIX}/"):
            return Match.NONE, {}
        return super().matches(scope)


def mount_web(app: FastAPI, directory: Path = WEB_DIR) -> None:
    """Serve the planner page at ``/`` (nothing is mounted when the directory is absent)."""
    if (directory / "index.html").is_file():
        app.router.routes.append(
            WebMount("/", app=WebFiles(directory=directory, html=True), name="web")
        )
