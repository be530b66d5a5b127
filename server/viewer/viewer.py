"""The 3D viewer: a viser server on 127.0.0.1 showing every live run, posed at a fixed rate.

One loop thread reads each live run's newest frame (``RunControl.frame``, the slot the
WebSocket stream reads too, so the viewer never holds a run up) and poses its vehicle; the
browser reaches viser only through the relay on the public port (``relay.py``). Each browser
gets its own panel: run picker, play/pause/speed, follow camera, live plots, event
notifications, and an ensemble picker that shows an ensemble's probability corridor in that
browser's scene (refreshed by a slower watcher thread as members arrive, never by the loop).
Waypoints are draggable; a finished drag stores a new mission revision.
"""

from __future__ import annotations

import contextlib
import io
import logging
import math
import threading
import time
from collections import deque
from dataclasses import dataclass, field
from typing import Any
from urllib.parse import parse_qs, urlsplit

import numpy as np
import viser
import viser.uplot

from missions.geodesy import LocalFrame

from .. import store
from ..batch_jobs import BatchJobs
from ..db import Database
from ..problems import ApiProblem
from ..routes import ROW_ID_MAX
from ..run_manager import RunControl, RunManager
from ..services import VehicleCatalogue
from . import ensembles, frames
from .corridor import CorridorScene
from .ensembles import EnsembleCorridor, EnsembleEntry
from .missions import RunMission, load, move_waypoint
from .scene import WAYPOINT, RunScene, configure_world
from .vehicle_models import vehicle_model

log = logging.getLogger("glidestation.viewer")

PLOT_EVERY_S = 1.0  # plots are redrawn at this period (each redraw sends the window)
PLOT_WINDOW = 300  # samples kept per run for the plots
ENSEMBLE_POLL_S = 1.0  # the ensemble list and the progress of the shown ones, this often
NO_ENSEMBLE = "(none)"
MAX_SCENES = 8  # finished runs stay on show until this many runs are in the scene
CAMERA_NEAR_M, CAMERA_FAR_M = 0.1, 50_000.0
FOLLOW_SETTLE_S = 1.5  # the follow camera's first offset is re-sent this long
SPEEDS = ("1", "10", "100", "max")  # as the runs API takes them
PLOTS = (("depth_m", "depth, m"), ("pitch_deg", "pitch, °"), ("speed_mps", "speed, m/s"),
         ("battery_soc", "battery, share"))  # fmt: skip
# event kinds that raise a notification: (title, colour)
NOTIFY = {
    "surfaced": ("Surfaced", "blue"), "waypoint": ("Waypoint reached", "green"),
    "docked": ("Docked", "teal"), "abort": ("Abort", "red"),
}  # fmt: skip


class LoopbackViser(viser.ViserServer):
    """A viser server that never opens viser's public share tunnel, whatever a client asks."""

    def request_share_url(self, verbose: bool = True) -> str | None:
        return None


@dataclass
class RunView:
    """One run in the scene and what the loop has shown of it."""

    mission: RunMission
    scene: RunScene
    live: bool = True
    status: str = "queued"
    seq: int = -1
    n_events: int = 0
    history: deque[dict[str, Any]] = field(default_factory=lambda: deque(maxlen=PLOT_WINDOW))
    handles: list[Any] = field(default_factory=list)  # the waypoint gizmos


def _requested(server: viser.ViserServer, client_id: int, key: str) -> int | None:
    """The ``run`` or ``ensemble`` the relay put in the query of this client's connection.

    viser keeps the raw connection of each client (pinned viser ``<1.2``); the relay copies the
    browser's ``?run=`` and ``?ensemble=`` there because the browser's own socket URL carries
    no query.
    """
    connections = getattr(server._websock_server, "_live_connections", {})
    conn = connections.get(client_id)
    request = getattr(conn, "request", None)
    if request is None:
        return None
    values = parse_qs(urlsplit(request.path).query).get(key, [])
    if not values or not values[0].isdigit() or int(values[0]) > ROW_ID_MAX:
        return None  # not an id any table could hold
    return int(values[0])


class Viewer:
    """The viser server, its scene of runs and its loop."""

    def __init__(
        self,
        runs: RunManager,
        db: Database,
        catalogue: VehicleCatalogue,
        port: int = 0,
        rate_hz: float = 25.0,
        jobs: BatchJobs | None = None,
    ) -> None:
        """``jobs``: the app's ensembles and sweeps, whose running aggregates the corridors of
        running ensembles are drawn from (else they are aggregated from the database)."""
        self.runs = runs
        self.db = db
        self.catalogue = catalogue
        self.jobs = jobs
        self.rate_hz = rate_hz
        self.views: dict[int, RunView] = {}
        self.panels: dict[int, ClientPanel] = {}
        self._unshowable: set[int] = set()
        self.reference: LocalFrame | None = None  # the scene's (0, 0): the first mission's origin
        self.ensembles: list[EnsembleEntry] = []  # the picker's, newest first
        self.corridors: dict[int, EnsembleCorridor] = {}  # built once per change, shared
        self._ensemble_names: dict[int, str] = {}
        self._unshowable_ensembles: set[int] = set()  # logged once, not rebuilt every poll
        self._lock = threading.RLock()  # views and panels: the loop and viser's callbacks
        self._stop = threading.Event()
        with contextlib.redirect_stdout(io.StringIO()):  # viser prints its own address banner
            self.server = LoopbackViser(host="127.0.0.1", port=port, verbose=False)
        self.server.gui.configure_theme(show_share_button=False, show_logo=False, dark_mode=True)
        self.server.gui.set_panel_label("Glide Station")
        configure_world(self.server)
        self.server.initial_camera.position = (-120.0, -120.0, 80.0)
        self.server.initial_camera.look_at = (0.0, 0.0, -10.0)
        # mission areas span kilometres: the default 1 km far plane would cut them off
        self.server.initial_camera.near = CAMERA_NEAR_M
        self.server.initial_camera.far = CAMERA_FAR_M
        self.server.on_client_connect(self._connected)
        self.server.on_client_disconnect(self._disconnected)
        self._thread = threading.Thread(target=self._loop, name="viewer", daemon=True)
        self._thread.start()
        self._watcher = threading.Thread(target=self._watch_ensembles, name="viewer-ensembles",
                                         daemon=True)  # fmt: skip
        self._watcher.start()
        log.info("3D viewer on 127.0.0.1:%d (relayed at /viewer/)", self.port)

    @property
    def port(self) -> int:
        return self.server.get_port()

    def stop(self) -> None:
        self._stop.set()
        self._thread.join(5.0)
        self._watcher.join(5.0)
        self.server.stop()

    def offset_of(self, frame: LocalFrame) -> tuple[float, float]:
        """Where a mission's origin is in the scene (the first mission shown is its (0, 0)),
        so runs and ensembles of one area stand where they are to each other."""
        with self._lock:
            if self.reference is None:
                self.reference = frame
            return self.reference.to_local(frame.lat_deg, frame.lon_deg)

    # runs in the scene -----------------------------------------------------------------------
    def _add(self, run_id: int, live: bool) -> RunView | None:
        if run_id in self._unshowable:
            return None
        try:
            mission = load(self.db, self.catalogue, run_id)
            model = vehicle_model(mission.resolved.vehicle)
            offset = self.offset_of(mission.resolved.frame)
            scene = RunScene(self.server, run_id, mission.resolved, mission.plan, model, offset)
        except Exception as e:  # shown once in the log, not retried every frame
            self._unshowable.add(run_id)
            detail = e.detail if isinstance(e, ApiProblem) else f"{type(e).__name__}: {e}"
            log.warning("run %d cannot be shown in the viewer: %s", run_id, detail)
            return None
        view = RunView(mission, scene, live=live)
        if not live:
            self._replay(view)
        self._waypoint_gizmos(view)
        self.views[run_id] = view
        self._prune()
        for panel in self.panels.values():
            panel.runs_changed()
        return view

    def _replay(self, view: RunView) -> None:
        """A finished run: its stored (decimated) track as the trail, posed at its end."""
        with self.db.sessions() as session:
            record = store.get_run(session, view.scene.run_id)
            view.status = record.status
            rows = [row for _, row in store.telemetry(session, record.id, None, None)]
        for row in rows:
            view.scene.pose(row)
            view.history.append(row)
        view.scene.flush_trail()

    def _prune(self) -> None:
        finished = [k for k, v in self.views.items() if not v.live]
        while len(self.views) > MAX_SCENES and finished:
            self.views.pop(finished.pop(0)).scene.remove()

    def view(self, run_id: int) -> RunView | None:
        """The run's view, loading a run that is not in the scene yet."""
        with self._lock:
            found = self.views.get(run_id)
            if found is None:
                found = self._add(run_id, live=self.runs.control(run_id) is not None)
            return found

    # waypoint editing ------------------------------------------------------------------------
    def _waypoint_gizmos(self, view: RunView) -> None:
        for handle in view.handles:
            handle.remove()
        view.handles = []
        root = f"{view.scene.root}/waypoints"
        size = max(8.0, 0.03 * (view.scene.area[1] - view.scene.area[0]))
        for b, i, p in view.scene.waypoint_positions():
            gizmo = self.server.scene.add_transform_controls(
                f"{root}/b{b}_w{i}", scale=size, position=p, active_axes=(True, True, False),
                disable_rotations=True, disable_sliders=False,
                translation_limits=((-1e7, 1e7), (-1e7, 1e7), (0.0, 0.0)),
            )  # fmt: skip
            self.server.scene.add_icosphere(f"{root}/b{b}_w{i}/marker", radius=size / 6,
                                            color=WAYPOINT)  # fmt: skip
            self.server.scene.add_label(f"{root}/b{b}_w{i}/label", f"WP {i + 1}",
                                        position=(0.0, 0.0, size / 3))  # fmt: skip
            gizmo.on_update(self._on_drag(view.scene.run_id, b, i))
            view.handles.append(gizmo)

    def _on_drag(self, run_id: int, behaviour: int, index: int) -> Any:
        def moved(event: viser.TransformControlsEvent) -> None:
            if event.phase != "end":
                return
            ned = frames.scene_to_ned(np.asarray(event.target.position))
            self.move_waypoint(run_id, behaviour, index, float(ned[0]), float(ned[1]),
                               event.client)  # fmt: skip

        return moved

    def move_waypoint(
        self, run_id: int, behaviour: int, index: int, north_m: float, east_m: float,
        client: viser.ClientHandle | None = None,
    ) -> int:  # fmt: skip
        """Store the run's mission with a waypoint moved; the new revision (0 if refused)."""
        with self._lock:
            view = self.views.get(run_id)
            if view is None:
                return 0
            try:
                mission, problem = move_waypoint(
                    self.db, self.catalogue, view.mission, behaviour, index, north_m, east_m
                )
            except ApiProblem as e:
                if client is not None:
                    client.add_notification("Waypoint not moved", e.detail, color="red",
                                            auto_close_seconds=8)  # fmt: skip
                self._waypoint_gizmos(view)  # back where the stored mission has them
                return 0
            view.mission = mission
            view.scene.resolved = mission.resolved
            view.scene.show_plan(mission.plan)
            self._waypoint_gizmos(view)
        if client is not None:
            body = problem or f"mission {mission.mission_id} is at revision {mission.revision}"
            client.add_notification("Waypoint moved", body, color="yellow" if problem else "green",
                                    auto_close_seconds=6)  # fmt: skip
        return mission.revision

    # clients ---------------------------------------------------------------------------------
    def _connected(self, client: viser.ClientHandle) -> None:
        wanted = _requested(self.server, client.client_id, "run")
        ensemble = _requested(self.server, client.client_id, "ensemble")
        corridor = self.corridor(ensemble) if ensemble is not None else None
        with self._lock:
            if wanted is not None:
                self.view(wanted)
            panel = ClientPanel(self, client, wanted)
            self.panels[client.client_id] = panel
            if ensemble is not None:
                panel.show_ensemble(ensemble, corridor, frame_camera=wanted is None)

    def _disconnected(self, client: viser.ClientHandle) -> None:
        with self._lock:
            self.panels.pop(client.client_id, None)

    def run_ids(self) -> list[int]:
        with self._lock:
            return sorted(self.views)

    # ensembles -------------------------------------------------------------------------------
    def corridor(self, ensemble_id: int) -> EnsembleCorridor | None:
        """The ensemble's corridor as last built (built now if it is not yet); None if there
        is no such ensemble."""
        with self._lock:
            found = self.corridors.get(ensemble_id)
        return found if found is not None else self._build(ensemble_id)

    def _build(self, ensemble_id: int) -> EnsembleCorridor | None:
        if ensemble_id in self._unshowable_ensembles:
            return None
        try:
            built = ensembles.load(self.db, self.catalogue, ensemble_id, self.jobs)
        except ApiProblem:  # no such ensemble
            return None
        except Exception as e:  # a summary the geometry cannot read: logged, not fatal
            self._unshowable_ensembles.add(ensemble_id)
            log.warning("ensemble %d cannot be shown in the viewer: %s: %s", ensemble_id,
                        type(e).__name__, e)  # fmt: skip
            return None
        with self._lock:
            self.corridors[ensemble_id] = built
            self._ensemble_names[ensemble_id] = built.name
        return built

    def ensemble_label(self, ensemble_id: int) -> str:
        name = self._ensemble_names.get(ensemble_id)
        return f"ensemble {ensemble_id} · {name}" if name else f"ensemble {ensemble_id}"

    def _watch_ensembles(self) -> None:
        """The picker's list and the shown corridors, refreshed off the pose loop: a corridor
        is built again only when its ensemble's members or status changed."""
        while not self._stop.wait(ENSEMBLE_POLL_S):
            try:
                self._refresh_ensembles()
            except Exception:  # the viewer carries on; the next poll tries again
                log.exception("viewer ensemble refresh failed")

    def _refresh_ensembles(self) -> None:
        listed = ensembles.entries(self.db)
        unnamed = [e.id for e in listed if e.id not in self._ensemble_names]
        if unnamed:
            self._ensemble_names.update(ensembles.names(self.db, unnamed))
        with self._lock:
            shown = {p.ensemble_id for p in self.panels.values() if p.ensemble_id is not None}
            list_changed = listed != self.ensembles
            self.ensembles = listed
            for gone in set(self.corridors) - shown:  # rebuilt when picked again
                del self.corridors[gone]
        by_id = {e.id: e for e in listed}
        for ensemble_id in shown - self._unshowable_ensembles:
            now = by_id.get(ensemble_id) or ensembles.entry(self.db, ensemble_id)
            built = self.corridors.get(ensemble_id)
            if now is None or (built is not None and built.entry.version == now.version):
                continue
            corridor = self._build(ensemble_id)
            if corridor is None:
                continue
            with self._lock:
                for panel in self.panels.values():
                    if panel.ensemble_id == ensemble_id:
                        panel.corridor_changed(corridor)
        if list_changed:
            with self._lock:
                for panel in self.panels.values():
                    panel.ensembles_changed()

    # the loop --------------------------------------------------------------------------------
    def _loop(self) -> None:
        period = 1.0 / self.rate_hz
        due = time.monotonic()
        plotted = 0.0
        while not self._stop.wait(max(0.0, due - time.monotonic())):
            due = max(due + period, time.monotonic() - period)  # a slow tick does not bunch up
            now = time.monotonic()
            plots = now - plotted >= PLOT_EVERY_S
            if plots:
                plotted = now
            try:
                self._tick(plots)
            except Exception:  # the viewer carries on; the runs never depend on it
                log.exception("viewer update failed")

    def _tick(self, plots: bool) -> None:
        with self._lock:
            live = {c.run_id: c for c in self.runs.controls()}
            for run_id, c in live.items():
                view = self.views.get(run_id) or self._add(run_id, live=True)
                if view is not None:
                    self._update(view, c)
            for run_id, view in self.views.items():
                if view.live and run_id not in live:
                    view.live = False
                    view.scene.flush_trail()
                    with self.db.sessions() as session:
                        view.status = store.get_run(session, run_id).status
            for panel in list(self.panels.values()):
                panel.tick(plots)

    def _update(self, view: RunView, c: RunControl) -> None:
        seq, row, n_events = c.frame.get()
        view.status = c.status
        if row is not None and seq != view.seq:
            view.seq = seq
            view.scene.pose(row)
            view.history.append(row)
        view.scene.advance(c.t)
        if n_events > view.n_events:
            events = c.events[view.n_events : n_events]
            view.n_events = n_events
            for e in events:
                self._notify(view.scene.run_id, e.kind, e.message, e.t_s)

    def _notify(self, run_id: int, kind: str, message: str, t_s: float) -> None:
        if kind not in NOTIFY:
            return
        title, colour = NOTIFY[kind]
        for panel in self.panels.values():
            if panel.run_id == run_id:
                panel.client.add_notification(
                    f"{title} (run {run_id})", f"t = {t_s:.0f} s: {message}", color=colour,
                    auto_close_seconds=8,
                )  # fmt: skip


class ClientPanel:
    """One browser's controls: which run, its playback, the camera, the plots."""

    def __init__(self, viewer: Viewer, client: viser.ClientHandle, run_id: int | None) -> None:
        self.viewer = viewer
        self.client = client
        ids = viewer.run_ids()
        self.run_id = run_id if run_id in ids else (ids[-1] if ids else None)
        self._offset: np.ndarray | None = None  # camera − vehicle the follow camera keeps
        self._placed_at = 0.0
        gui = client.gui
        self.picker = gui.add_dropdown("Run", self._options(ids), initial_value=self._label())
        self.status = gui.add_markdown("")
        self.ensemble_id: int | None = None  # whose corridor this browser shows
        self._corridor: CorridorScene | None = None
        self._syncing = False  # the panel is setting the ensemble picker itself
        with gui.add_folder("Ensemble"):
            self.ensemble_picker = gui.add_dropdown("Corridor", self._ensemble_options(),
                                                    initial_value=NO_ENSEMBLE)  # fmt: skip
            self.ensemble_status = gui.add_markdown("")
        with gui.add_folder("Playback"):
            self.pause = gui.add_button("Pause", icon=viser.Icon.PLAYER_PAUSE)
            self.resume = gui.add_button("Play", icon=viser.Icon.PLAYER_PLAY)
            self.speed = gui.add_dropdown("Speed", SPEEDS, initial_value=self._run_speed())
        with gui.add_folder("View"):
            self.follow = gui.add_checkbox("Follow vehicle", initial_value=True)
            self.scale = gui.add_slider("Model scale", 1.0, 50.0, 1.0, 1.0)
            self.overview = gui.add_button("Overview", icon=viser.Icon.MAP)
        self.plots = {}
        with gui.add_folder("Plots"):
            for key, label in PLOTS:
                self.plots[key] = gui.add_uplot(
                    (np.zeros(1), np.zeros(1)),
                    ({"label": "t, s"}, {"label": label, "stroke": "#00c8ff", "width": 2}),
                    title=label, aspect=2.0, scales={"x": {"time": False}},
                )  # fmt: skip
        self.picker.on_update(lambda _: self._picked())
        self.ensemble_picker.on_update(lambda _: self._ensemble_picked())
        self.pause.on_click(lambda _: self._control("pause"))
        self.resume.on_click(lambda _: self._control("resume"))
        self.speed.on_update(lambda _: self._control("speed"))
        self.scale.on_update(lambda _: self._scale())
        self.overview.on_click(lambda _: self._overview())
        self.follow.on_update(lambda _: self._reset_follow())
        self._shown_options = ids

    def _label(self) -> str:
        return "(no run)" if self.run_id is None else f"run {self.run_id}"

    @staticmethod
    def _options(ids: list[int]) -> list[str]:
        return [f"run {i}" for i in ids] or ["(no run)"]

    def runs_changed(self) -> None:
        ids = self.viewer.run_ids()
        if ids == self._shown_options:
            return
        self._shown_options = ids
        if self.run_id is None and ids:
            self.run_id = ids[-1]
        self.picker.options = self._options(ids)
        self.picker.value = self._label()

    def _picked(self) -> None:
        value = self.picker.value
        self.run_id = int(value.split()[1]) if value.startswith("run ") else None
        self._reset_follow()
        self.speed.value = self._run_speed()

    def _run_speed(self) -> str:
        """The picked run's speed as the dropdown shows it."""
        c = self.viewer.runs.control(self.run_id) if self.run_id is not None else None
        if c is None:
            return "10"
        label = "max" if c.speed is None else f"{c.speed:g}"
        return label if label in SPEEDS else "10"

    def _reset_follow(self) -> None:
        self._offset = None

    def _scale(self) -> None:
        view = self.viewer.views.get(self.run_id) if self.run_id is not None else None
        if view is not None:
            view.scene.set_model_scale(float(self.scale.value))

    def _overview(self) -> None:
        """The whole mission area (of the run, or else of the ensemble shown) from above its
        south-west corner; following stops."""
        view = self.viewer.views.get(self.run_id) if self.run_id is not None else None
        if view is not None:
            self._look_over(view.scene.offset, view.scene.area, view.mission.resolved.max_depth_m)
        elif self._corridor is not None and self.ensemble_id is not None:
            corridor = self.viewer.corridors.get(self.ensemble_id)
            if corridor is not None:
                self._look_over(self._corridor.offset, corridor.area, corridor.max_depth_m)

    def _look_over(
        self, offset: np.ndarray, area: tuple[float, float, float, float], depth: float
    ) -> None:
        self.follow.value = False
        n0, n1, e0, e1 = area
        centre = offset + frames.position((n0 + n1) / 2, (e0 + e1) / 2, depth / 2)
        size = max(n1 - n0, e1 - e0)
        cam = self.client.camera
        with self.client.atomic():
            cam.position = centre + np.array([-0.45 * size, -0.6 * size, 0.45 * size])
            cam.look_at = centre

    def _control(self, action: str) -> None:
        """Pause, resume or re-pace the picked run through the run manager."""
        if self.run_id is None or (action == "speed" and self.speed.value == self._run_speed()):
            return  # nothing to change (also when the dropdown follows a newly picked run)
        runs = self.viewer.runs
        try:
            with self.viewer.db.sessions() as session:
                record = store.get_run(session, self.run_id)
                if action == "pause":
                    runs.pause(record)
                elif action == "resume":
                    runs.resume(record)
                else:
                    value = self.speed.value
                    runs.set_speed(record, None if value == "max" else float(value))
        except ApiProblem as e:
            self.client.add_notification("Run control", e.detail, color="red",
                                         auto_close_seconds=6)  # fmt: skip

    def tick(self, plots: bool) -> None:
        view = self.viewer.views.get(self.run_id) if self.run_id is not None else None
        if view is None:
            return
        if self.follow.value:
            self._follow(view)
        if plots:
            self._plot(view)

    def _follow(self, view: RunView) -> None:
        """Keep the camera's offset from the vehicle, so the user may orbit while it follows.

        The first offset (behind and above the vehicle) is sent again for a moment: camera
        reports the browser had on their way would otherwise undo it.
        """
        p = view.scene.position
        cam = self.client.camera
        now = time.monotonic()
        if self._offset is None:
            length = view.mission.resolved.vehicle.spec.geometry.length_m.value
            d = 2.0 * length * float(self.scale.value) + 2.0
            h = view.scene.heading_rad
            back = -np.array([math.sin(h), math.cos(h), 0.0])  # in scene (E, N, U)
            right = np.array([math.cos(h), -math.sin(h), 0.0])
            # three-quarters from behind, on the starboard side, from above
            self._offset = d * (0.55 * back + 0.6 * right + np.array([0.0, 0.0, 0.45]))
            self._placed_at = now
        if now - self._placed_at < FOLLOW_SETTLE_S:
            with self.client.atomic():
                cam.position = p + self._offset
                cam.look_at = p
            return
        cam.position = np.asarray(cam.position) + (p - np.asarray(cam.look_at))

    def _plot(self, view: RunView) -> None:
        rows = list(view.history)
        c = view.scene.run_id
        t = np.array([r["t_s"] for r in rows], dtype=float)
        state = f"**run {c}** · {view.status}"
        if rows:
            last = rows[-1]
            state += (f" · t = {last['t_s']:.0f} s · depth {last['depth_m']:.1f} m · "
                      f"battery {100 * last['battery_soc']:.1f} %")  # fmt: skip
        self.status.content = state
        if len(rows) < 2:
            return
        for key, handle in self.plots.items():
            handle.data = (t, np.array([r[key] for r in rows], dtype=float))

    # the ensemble corridor -------------------------------------------------------------------
    def _ensemble_options(self) -> list[str]:
        ids = [e.id for e in self.viewer.ensembles]
        if self.ensemble_id is not None and self.ensemble_id not in ids:
            ids.insert(0, self.ensemble_id)  # asked for by the page before it has members
        return [NO_ENSEMBLE, *(self.viewer.ensemble_label(i) for i in ids)]

    def _ensemble_value(self) -> str:
        if self.ensemble_id is None:
            return NO_ENSEMBLE
        return self.viewer.ensemble_label(self.ensemble_id)

    def ensembles_changed(self) -> None:
        options, value = self._ensemble_options(), self._ensemble_value()
        # viser calls the picker's callback on these assignments too (and resets a value its
        # new options lack to the first): not a pick
        self._syncing = True
        try:
            if list(self.ensemble_picker.options) != options:
                self.ensemble_picker.options = options
            if self.ensemble_picker.value != value:
                self.ensemble_picker.value = value
        finally:
            self._syncing = False

    def _ensemble_picked(self) -> None:
        value = self.ensemble_picker.value
        if self._syncing or value == self._ensemble_value():
            return  # the picker following the panel, or the same one again
        wanted = int(value.split()[1]) if value.startswith("ensemble ") else None
        corridor = self.viewer.corridor(wanted) if wanted is not None else None
        with self.viewer._lock:
            self.show_ensemble(wanted, corridor, frame_camera=True)

    def show_ensemble(
        self, ensemble_id: int | None, corridor: EnsembleCorridor | None, frame_camera: bool
    ) -> None:
        """Show this ensemble's corridor in this browser (or none), the camera over it."""
        if self._corridor is not None:
            self._corridor.remove()
            self._corridor = None
        self.ensemble_id = ensemble_id
        if corridor is not None:
            self._place(corridor)
            if frame_camera:
                self._look_over(self._corridor.offset, corridor.area, corridor.max_depth_m)
        self._describe(corridor)
        self.ensembles_changed()

    def corridor_changed(self, corridor: EnsembleCorridor) -> None:
        """Members arrived or the ensemble ended: the corridor drawn again."""
        if self._corridor is None:
            self._place(corridor)
        else:
            self._corridor.show(corridor.geometry)
        self._describe(corridor)

    def _place(self, corridor: EnsembleCorridor) -> None:
        offset = self.viewer.offset_of(corridor.frame)
        self._corridor = CorridorScene(self.client.scene, corridor.entry.id, offset,
                                       corridor.track_ned)  # fmt: skip
        self._corridor.show(corridor.geometry)

    def _describe(self, corridor: EnsembleCorridor | None) -> None:
        if self.ensemble_id is None:
            self.ensemble_status.content = ""
        elif corridor is None:
            self.ensemble_status.content = f"no ensemble {self.ensemble_id}"
        else:
            e = corridor.entry
            bands = ", ".join(f"{lo}–{hi}" for lo, hi in corridor.geometry.pairs) or "none yet"
            self.ensemble_status.content = (
                f"**ensemble {e.id}** · {corridor.name} · {e.status} · {e.done}/{e.members} "
                f"members · corridor of {corridor.flown} flown ({bands}; the line is p50)"
            )
