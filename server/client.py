"""A small Python client for the Glide Station API (needs only ``httpx``).

>>> from server.client import GlideStation
>>> with GlideStation("http://127.0.0.1:8000", token="...") as gs:
...     m = gs.create_mission(mission_document)
...     gs.validate_mission(m["id"])
...     plan = gs.plan_mission(m["id"])
...     run = gs.wait_for_run(gs.start_run(m["id"], speed="max")["id"])

Every error the server answers raises ``ApiError`` with the problem details: ``status``,
``title``, ``detail`` and, for validation, ``issues`` (``path``, ``value``, ``reason``).
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from typing import Any

import httpx

API_PREFIX = "/api/v1"
DOWNLOADS = ("telemetry.csv", "telemetry.json", "trajectory.csv")
RUN_FINISHED = frozenset({"completed", "aborted", "failed", "stopped", "interrupted"})


class ApiError(Exception):
    """An error answer of the server, as its RFC 9457 problem document."""

    def __init__(self, status: int, problem: Mapping[str, Any]) -> None:
        self.status = status
        self.problem = dict(problem)
        self.title = str(problem.get("title", ""))
        self.detail = str(problem.get("detail", ""))
        self.issues: list[dict[str, Any]] = list(problem.get("issues") or [])
        super().__init__(f"{status} {self.title}: {self.detail}")


class GlideStation:
    """The API of one server; ``token`` is needed for anything that changes what is stored."""

    def __init__(
        self,
        base_url: str = "http://127.0.0.1:8000",
        token: str | None = None,
        *,
        timeout: float = 60.0,
        transport: httpx.BaseTransport | None = None,
    ) -> None:
        headers = {"Authorization": f"Bearer {token}"} if token else {}
        self._http = httpx.Client(
            base_url=base_url.rstrip("/") + API_PREFIX,
            headers=headers,
            timeout=timeout,
            transport=transport,
        )

    def close(self) -> None:
        self._http.close()

    def __enter__(self) -> GlideStation:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _request(self, method: str, path: str, **kw: Any) -> httpx.Response:
        r = self._http.request(method, path, **kw)
        if r.status_code >= 400:
            try:
                problem = r.json()
            except ValueError:
                problem = {"title": r.reason_phrase, "detail": r.text[:200]}
            raise ApiError(r.status_code, problem if isinstance(problem, dict) else {})
        return r

    def _json(self, method: str, path: str, **kw: Any) -> Any:
        return self._request(method, path, **kw).json()

    # service ---------------------------------------------------------------------------------
    def health(self) -> dict[str, Any]:
        return self._json("GET", "/health")

    def version(self) -> dict[str, Any]:
        return self._json("GET", "/version")

    # vehicles --------------------------------------------------------------------------------
    def vehicles(self) -> list[dict[str, Any]]:
        """Presets and custom vehicles, summarised."""
        return self._json("GET", "/vehicles")["vehicles"]

    def vehicle(self, name: str) -> dict[str, Any]:
        """One vehicle with every parameter and its source (``spec``)."""
        return self._json("GET", f"/vehicles/{name}")

    def create_vehicle(self, document: Mapping[str, Any]) -> dict[str, Any]:
        return self._json("POST", "/vehicles", json=dict(document))

    def update_vehicle(
        self, name: str, document: Mapping[str, Any], revision: int
    ) -> dict[str, Any]:
        return self._json(
            "PUT", f"/vehicles/{name}", json={"revision": revision, "vehicle": dict(document)}
        )

    def delete_vehicle(self, name: str) -> None:
        self._request("DELETE", f"/vehicles/{name}")

    def steady_glide(self, vehicle: str, **givens: float) -> dict[str, Any]:
        """One pair: ``glide_angle_deg``+``speed_mps``, ``pitch_deg``+``net_buoyancy_kg`` or
        ``net_buoyancy_kg``+``moving_mass_x_m``; optionally ``water_density_kgm3``."""
        return self._json("POST", f"/vehicles/{vehicle}/steady-glide", json=givens)

    def steady_spiral(self, vehicle: str, **givens: float) -> dict[str, Any]:
        """``net_buoyancy_kg``, ``moving_mass_x_m`` and ``moving_mass_roll_deg`` (or
        ``moving_mass_y_m``); optionally ``water_density_kgm3``."""
        return self._json("POST", f"/vehicles/{vehicle}/steady-spiral", json=givens)

    # missions --------------------------------------------------------------------------------
    def missions(self, limit: int = 50, offset: int = 0) -> dict[str, Any]:
        """A page: ``items``, ``total``, ``limit``, ``offset``."""
        return self._json("GET", "/missions", params={"limit": limit, "offset": offset})

    def mission(self, mission_id: int) -> dict[str, Any]:
        return self._json("GET", f"/missions/{mission_id}")

    def create_mission(self, document: Mapping[str, Any]) -> dict[str, Any]:
        return self._json("POST", "/missions", json=dict(document))

    def update_mission(
        self, mission_id: int, document: Mapping[str, Any], revision: int
    ) -> dict[str, Any]:
        """Replace a mission; raises ``ApiError`` 409 if it changed since ``revision``."""
        return self._json(
            "PUT", f"/missions/{mission_id}", json={"revision": revision, "mission": dict(document)}
        )

    def delete_mission(self, mission_id: int) -> None:
        self._request("DELETE", f"/missions/{mission_id}")

    def validate(self, document: Mapping[str, Any]) -> dict[str, Any]:
        """Check a mission document without storing it; ``ApiError`` 422 lists the issues."""
        return self._json("POST", "/missions/validate", json=dict(document))

    def validate_mission(self, mission_id: int) -> dict[str, Any]:
        return self._json("POST", f"/missions/{mission_id}/validate")

    def plan_mission(self, mission_id: int) -> dict[str, Any]:
        """The predictions: legs, waypoint ETAs, duration, energy, battery, ``fits``."""
        return self._json("POST", f"/missions/{mission_id}/plan")

    def export_mission(self, mission_id: int, format: str = "json") -> str:
        """``qgc-plan``, ``wpl`` or ``json`` text."""
        return self._request(
            "GET", f"/missions/{mission_id}/export", params={"format": format}
        ).text

    def import_mission(
        self,
        text: str | bytes,
        format: str,
        vehicle: str | None = None,
        name: str | None = None,
    ) -> dict[str, Any]:
        """Store a mission from a QGC ``.plan``, ``QGC WPL 110`` text or mission JSON."""
        params = {k: v for k, v in (("format", format), ("vehicle", vehicle), ("name", name)) if v}
        content = text.encode("utf-8") if isinstance(text, str) else text
        media = "text/plain" if format == "wpl" else "application/json"
        return self._json(
            "POST", "/missions/import", params=params, content=content,
            headers={"Content-Type": media},
        )  # fmt: skip

    # runs ------------------------------------------------------------------------------------
    def start_run(self, mission_id: int, speed: int | str = "max") -> dict[str, Any]:
        """Fly a stored mission in the server's background: ``speed`` 1, 10, 100 or "max"."""
        return self._json("POST", f"/missions/{mission_id}/runs", json={"speed": speed})

    def run_status(self, run_id: int) -> dict[str, Any]:
        """Status, progress, sim time and events so far; ``summary`` once finished."""
        return self._json("GET", f"/runs/{run_id}")

    def runs(
        self, limit: int = 50, offset: int = 0, mission_id: int | None = None
    ) -> dict[str, Any]:
        """A page of runs: ``items``, ``total``, ``limit``, ``offset``."""
        params: dict[str, int] = {"limit": limit, "offset": offset}
        if mission_id is not None:
            params["mission_id"] = mission_id
        return self._json("GET", "/runs", params=params)

    def wait_for_run(
        self, run_id: int, timeout: float = 600.0, poll: float = 0.2
    ) -> dict[str, Any]:
        """Poll until the run has finished; its final status. ``TimeoutError`` past ``timeout``."""
        deadline = time.monotonic() + timeout
        while True:
            run = self.run_status(run_id)
            if run["status"] in RUN_FINISHED:
                return run
            if time.monotonic() > deadline:
                raise TimeoutError(f"run {run_id} still {run['status']} after {timeout} s")
            time.sleep(poll)

    def pause_run(self, run_id: int) -> dict[str, Any]:
        return self._json("POST", f"/runs/{run_id}/pause")

    def resume_run(self, run_id: int) -> dict[str, Any]:
        return self._json("POST", f"/runs/{run_id}/resume")

    def set_run_speed(self, run_id: int, speed: int | str) -> dict[str, Any]:
        return self._json("POST", f"/runs/{run_id}/speed", json={"speed": speed})

    def surface_run(self, run_id: int) -> dict[str, Any]:
        """Ask the vehicle to surface at its next chance, then carry on."""
        return self._json("POST", f"/runs/{run_id}/surface")

    def stop_run(self, run_id: int) -> dict[str, Any]:
        return self._json("POST", f"/runs/{run_id}/stop")

    # telemetry -------------------------------------------------------------------------------
    def telemetry(
        self,
        run_id: int,
        start_s: float | None = None,
        end_s: float | None = None,
        every_s: float | None = None,
    ) -> dict[str, Any]:
        """The run's stored samples in a time range: ``count`` and ``columns`` (arrays)."""
        params = {k: v for k, v in (("start_s", start_s), ("end_s", end_s),
                                    ("every_s", every_s)) if v is not None}  # fmt: skip
        return self._json("GET", f"/runs/{run_id}/telemetry", params=params)

    def download(self, run_id: int, kind: str = "telemetry.csv", **params: float) -> str:
        """A run's file as text: ``telemetry.csv``, ``telemetry.json`` (both take the
        ``telemetry`` filters) or ``trajectory.csv`` (every control update)."""
        if kind not in DOWNLOADS:
            raise ValueError(f"kind must be one of {', '.join(DOWNLOADS)}, not {kind!r}")
        return self._request("GET", f"/runs/{run_id}/{kind}", params=params).text

    def download_netcdf(self, run_id: int, convention: str = "glider-dac") -> bytes:
        """A run as a NetCDF file: ``glider-dac`` (IOOS Glider DAC 2.0) or ``og1``
        (OceanGliders); open it with ``netCDF4.Dataset("x.nc", memory=data)``."""
        return self._request(
            "GET", f"/runs/{run_id}/telemetry.nc", params={"convention": convention}
        ).content

    # MAVLink ---------------------------------------------------------------------------------
    def mavlink_vehicles(self) -> dict[str, Any]:
        """The gateway's vehicles: ports, system ids, modes and the runs they fly."""
        return self._json("GET", "/mavlink/vehicles")

    def open_mavlink_vehicle(self, mission_id: int, **options: Any) -> dict[str, Any]:
        """A MAVLink vehicle for a stored mission; options ``port``, ``system_id``,
        ``autopilot`` ("ardupilot" or "px4")."""
        return self._json("POST", "/mavlink/vehicles", json={"mission_id": mission_id, **options})

    def close_mavlink_vehicle(self, system_id: int) -> None:
        self._request("DELETE", f"/mavlink/vehicles/{system_id}")

    def download_tlog(self, run_id: int) -> bytes:
        """The MAVLink telemetry log of a run flown by a gateway vehicle."""
        return self._request("GET", f"/runs/{run_id}/tlog").content

    # ensembles and sweeps ----------------------------------------------------------------------
    def start_ensemble(
        self,
        members: int,
        *,
        mission_id: int | None = None,
        mission: Mapping[str, Any] | None = None,
        perturbations: Mapping[str, Any] | None = None,
        seed: int = 0,
    ) -> dict[str, Any]:
        """Fly ``members`` perturbed copies of a stored mission or of a mission document."""
        body: dict[str, Any] = {"members": members, "seed": seed}
        given = (("mission_id", mission_id), ("mission", mission), ("perturbations", perturbations))
        body.update({k: v for k, v in given if v is not None})
        return self._json("POST", "/ensembles", json=body)

    def start_sweep(self, spec: Mapping[str, Any]) -> dict[str, Any]:
        return self._json("POST", "/sweeps", json={"spec": dict(spec)})

    def batch_status(self, kind: str, job_id: int) -> dict[str, Any]:
        """``kind`` is ``ensembles`` or ``sweeps``: status, ``done``, ``failed``, ``progress``."""
        return self._json("GET", f"/{kind}/{job_id}")

    def wait_for_batch(
        self, kind: str, job_id: int, timeout: float = 3600.0, poll: float = 0.5
    ) -> dict[str, Any]:
        """Poll an ensemble or sweep until it has finished; its final status."""
        deadline = time.monotonic() + timeout
        while (job := self.batch_status(kind, job_id))["status"] in ("queued", "running"):
            if time.monotonic() > deadline:
                raise TimeoutError(f"{kind} {job_id} still {job['status']} after {timeout} s")
            time.sleep(poll)
        return job

    def batch_results(self, kind: str, job_id: int) -> dict[str, Any]:
        """An ensemble's aggregate (``summary``) or a sweep's points (``results``) so far."""
        return self._json("GET", f"/{kind}/{job_id}/results")

    def cancel_batch(self, kind: str, job_id: int) -> dict[str, Any]:
        return self._json("POST", f"/{kind}/{job_id}/cancel")

    def ensemble_members(
        self,
        ensemble_id: int,
        *,
        since: int | None = None,
        limit: int = 50,
        offset: int = 0,
        track: bool = True,
    ) -> dict[str, Any]:
        """A page of an ensemble's finished members (``items``, ``total``): by index from
        ``offset``, or with ``since`` the ones recorded after that ``cursor`` of an earlier
        page, in the order they finished; ``track=False`` leaves their tracks out."""
        params: dict[str, Any] = {"limit": limit, "offset": offset, "track": track}
        if since is not None:
            params["since"] = since
        return self._json("GET", f"/ensembles/{ensemble_id}/members", params=params)

    def sweep_results(
        self, sweep_id: int, *, since: int | None = None, limit: int = 500
    ) -> dict[str, Any]:
        """A sweep's points so far (``results``, ``total``, ``cursor``): all of them by index,
        or with ``since`` at most ``limit`` finished after that ``cursor``, as they finished."""
        params = {} if since is None else {"since": since, "limit": limit}
        return self._json("GET", f"/sweeps/{sweep_id}/results", params=params)

    def sweep_spec(self, sweep_id: int) -> dict[str, Any]:
        """The spec document a sweep was started with."""
        return self._json("GET", f"/sweeps/{sweep_id}/spec")

    def sweep_examples(self) -> list[dict[str, Any]]:
        """The seed-study specs the server ships: ``file``, ``text`` (YAML), ``spec``, points."""
        return self._json("GET", "/sweeps/examples")["items"]

    def check_sweep(self, spec: Mapping[str, Any] | str) -> dict[str, Any]:
        """A spec (a document, or YAML/JSON text) as the server reads it, with its point count;
        starts nothing. A spec that does not validate raises ``ApiError`` with its issues."""
        if isinstance(spec, str):
            return self._json("POST", "/sweeps/check", content=spec.encode("utf-8"),
                              headers={"Content-Type": "application/yaml"})  # fmt: skip
        return self._json("POST", "/sweeps/check", json=dict(spec))
