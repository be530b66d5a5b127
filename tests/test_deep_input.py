"""Documents nested hundreds of levels deep get a 422 naming the field, never a 500, and
nothing stored before is lost."""

from __future__ import annotations

import re

import httpx
import pytest
from server_harness import assert_problem, auth, example
from test_server_http import custom_slocum

from server.nesting import json_too_deep
from sim_core.errors import MAX_NESTING, NESTED_TOO_DEEPLY, GlideStationError, jsonable, too_deep

# past the limit; where the recursive renderers used to fail; past the JSON parser's own limit
DEPTHS = (MAX_NESTING + 1, 600, 5000)


def nested_list(n: int) -> str:
    return "[" * n + "1" + "]" * n


def nested_object(n: int) -> str:
    return '{"a": ' * n + "1" + "}" * n


def deep_yaml(n: int) -> str:
    """Block sequences in the compact form (``- - 1``): two bytes a level."""
    return "- " * n + "1\n"


def deep_yaml_mapping(n: int) -> str:
    return "".join("  " * i + f"k{i}:\n" for i in range(n)) + "  " * n + "v: 1\n"


# where a deep value sits: the body itself, or a field of what the endpoint reads
PLACES = {
    "body": lambda v: v,
    "field": lambda v: f'{{"spec": {v}, "mission": {v}, "document": {v}}}',
    "sweep grid": lambda v: (
        f'{{"spec": {{"schema": "glidestation.sweep/1", "grid": {{"a": {v}}}}}}}'
    ),
}
# the path each place names, up to where the nesting passes the limit
EXPECTED = {
    ("body", "list"): "[0]" * MAX_NESTING,
    ("body", "object"): ".".join(["a"] * MAX_NESTING),
    ("field", "list"): "spec" + "[0]" * (MAX_NESTING - 1),
    ("field", "object"): ".".join(["spec"] + ["a"] * (MAX_NESTING - 1)),
    ("sweep grid", "list"): "spec.grid.a" + "[0]" * (MAX_NESTING - 3),
    ("sweep grid", "object"): ".".join(["spec.grid.a"] + ["a"] * (MAX_NESTING - 3)),
}


def test_json_depth_reads_strings_and_escapes() -> None:
    assert json_too_deep(nested_list(MAX_NESTING).encode()) is None
    assert json_too_deep(nested_list(MAX_NESTING + 1).encode()) == "[0]" * MAX_NESTING
    # brackets inside strings (escaped quotes or not) are text, not nesting
    for s in ('"' + "[" * 500 + '"', '"\\"' + "{" * 500 + '"', '"' + "]" * 500 + '"'):
        assert json_too_deep(f'{{"s": {s}, "t": [1]}}'.encode()) is None
    assert json_too_deep(('{"s": "' + "]" * 500 + '", "t": ' + nested_list(70) + "}").encode())
    body = '{"x": "[[", "k\\"q": [1, 2, ' + nested_list(100) + "]}"
    assert json_too_deep(body.encode()) == 'k"q[2]' + "[0]" * (MAX_NESTING - 2)
    assert json_too_deep(b'"unterminated \\" string [[[[' + b"[" * 100) is None


def test_deep_values_render_bounded_in_errors() -> None:
    value: object = 1
    for _ in range(5000):
        value = [value]
    shown = jsonable(value)
    for _ in range(MAX_NESTING):
        shown = shown[0]
    assert shown == "(nested too deeply to show)"
    assert too_deep(value, "(doc)") == "[0]" * MAX_NESTING
    assert too_deep({"a": [[1]]}, "(doc)") is None
    err = GlideStationError("spec.grid", value, "not a list of values")
    assert str(err).startswith("spec.grid: not a list of values (got [[[")
    assert err.as_dict()["field"] == "spec.grid"


def _document_endpoints(openapi: dict) -> list[tuple[str, str, list[str]]]:
    """Every endpoint that takes a body, with the media types it declares."""
    out = []
    for path, ops in openapi["paths"].items():
        for method, op in ops.items():
            if method in ("post", "put", "patch"):
                media = list(op.get("requestBody", {}).get("content", {}))
                out.append((method.upper(), path, media))
    return out


def _stored(http: httpx.Client) -> dict:
    """Everything the test stored, as the server returns it."""
    return {
        "missions": http.get("/missions").json(),
        "vehicles": http.get("/vehicles").json(),
        "environments": http.get("/environments").json(),
        "sweeps": http.get("/sweeps").json(),
        "ensembles": http.get("/ensembles").json(),
        "mission": http.get("/missions/1").json(),
        "vehicle": http.get("/vehicles/slocum_heavy").json(),
        "environment": http.get("/environments/harbour").json(),
    }


def test_deep_bodies_get_422_at_every_endpoint_and_nothing_is_lost(http: httpx.Client) -> None:
    for r in (
        http.post("/missions", json=example("slocum_route"), headers=auth()),
        http.post("/vehicles", json=custom_slocum(), headers=auth()),
        http.post("/environments", json={"name": "harbour"}, headers=auth()),
    ):
        assert r.status_code == 201, r.text
    before = _stored(http)
    endpoints = _document_endpoints(http.get("/openapi.json").json())
    assert len(endpoints) >= 20 and ("POST", "/api/v1/sweeps", ["application/json"]) in endpoints
    for method, path, _ in endpoints:  # the stored mission, vehicle and environment by name
        name = "harbour" if path.startswith("/api/v1/environments") else "slocum_heavy"
        url = re.sub(r"\{\w+\}", "1", path.replace("{name}", name)).removeprefix("/api/v1")
        for depth in DEPTHS:
            for shape, nest in (("list", nested_list), ("object", nested_object)):
                for place, wrap in PLACES.items():
                    for media in ("application/json", None):  # untyped bodies are read as JSON
                        headers = {**auth(), **({"Content-Type": media} if media else {})}
                        r = http.request(method, url, content=wrap(nest(depth)), headers=headers,
                                         params={"format": "json"})  # fmt: skip
                        problem = assert_problem(r, 422)
                        field = EXPECTED[place, shape]
                        assert problem["detail"] == f"{field}: {NESTED_TOO_DEEPLY}", (method, url)
                        assert problem["issues"] == [
                            {"path": field, "value": None, "reason": NESTED_TOO_DEEPLY}
                        ]
    assert _stored(http) == before
    assert http.get("/health").json() == {"status": "ok", "database": "ok"}


@pytest.mark.parametrize("depth", DEPTHS)
def test_deep_text_documents_get_422(http: httpx.Client, depth: int) -> None:
    """Bodies the endpoint parses itself: a YAML or JSON sweep spec, a mission file as text."""
    for text in (deep_yaml(depth), nested_list(depth)):
        for media in ("application/yaml", "text/plain"):
            r = http.post("/sweeps/check", content=text, headers={"Content-Type": media})
            problem = assert_problem(r, 422)
            assert NESTED_TOO_DEEPLY in problem["detail"], problem
    # the path when the YAML parser reads that deep, the file beyond its own limit
    r = http.post("/sweeps/check", content=deep_yaml_mapping(MAX_NESTING + 1))
    names = ".".join(f"k{i}" for i in range(MAX_NESTING))
    assert assert_problem(r, 422)["issues"][0]["path"] == names
    text = {**auth(), "Content-Type": "text/plain"}
    for fmt in ("json", "qgc-plan"):
        r = http.post("/missions/import", content=nested_object(depth), headers=text,
                      params={"format": fmt, "vehicle": "slocum"})  # fmt: skip
        problem = assert_problem(r, 422)
        assert problem["issues"][0]["path"] == ".".join(["a"] * MAX_NESTING)
        assert problem["issues"][0]["reason"] == NESTED_TOO_DEEPLY
