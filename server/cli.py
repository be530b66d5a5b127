"""The ``glidestation`` command line.

Every command prints a readable report, or one JSON object with ``--json``. Bad input exits
with code 2 and a message naming the field and the value; a run that fails exits with 1.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time
from collections.abc import Callable, Sequence
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import sim_core
from missions.output import plot_run, write_run
from missions.planner import check_fits, plan_mission
from missions.runner import MissionRunner
from missions.schema import Mission
from missions.validation import MissionError, load_mission, resolve
from sim_core import Controls, CurrentField, Environment, InitialState
from sim_core.errors import GlideStationError, SimulationError
from sim_core.simulation import summarize
from sim_core.vehicle_spec import VehicleSpec

from . import batch_cli


class UsageError(GlideStationError):
    """A bad combination of command-line options."""


def _parse_vector(text: str) -> tuple[float, float, float]:
    parts = text.split(",")
    try:
        values = tuple(float(p) for p in parts)
    except ValueError:
        values = ()
    if len(values) != 3 or not all(math.isfinite(v) for v in values):
        raise argparse.ArgumentTypeError(f"expected N,E,D in m/s, got {text!r}")
    return values  # type: ignore[return-value]


def _finite(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not math.isfinite(v):
        raise argparse.ArgumentTypeError(f"must be finite, got {text!r}")
    return v


def _environment(args: argparse.Namespace) -> Environment:
    kw: dict[str, Any] = {}
    if getattr(args, "current_ned_mps", None):
        kw["current"] = CurrentField.uniform(*args.current_ned_mps)
    rho = getattr(args, "water_density_kgm3", None)
    if rho is not None:
        if not 900 < rho < 1100:
            raise UsageError("--water-density-kgm3", rho, "seawater density must be 900-1100")
        return Environment.constant(rho, **kw)
    return Environment(**kw)


def _deg(v: float | None) -> float | None:
    return None if v is None else math.radians(v)


def _print(result: dict[str, Any], as_json: bool) -> None:
    if as_json:
        print(json.dumps(result, default=_json_default))
        return
    for k, v in result.items():
        if isinstance(v, float):
            print(f"{k:>24}: {v:.6g}")
        elif isinstance(v, list) and v and isinstance(v[0], float):
            print(f"{k:>24}: [{', '.join(f'{x:.6g}' for x in v)}]")
        else:
            print(f"{k:>24}: {v}")


def _json_default(o: Any) -> Any:
    if hasattr(o, "item"):
        return o.item()
    raise TypeError(f"not JSON serialisable: {type(o).__name__}")


def cmd_vehicles(args: argparse.Namespace) -> dict[str, Any]:
    vehicles = [sim_core.load_vehicle(n).describe() for n in sim_core.list_vehicles()]
    if not args.json:
        for v in vehicles:
            print(f"{v['name']:<12} {v['title']}  ({v['mass_kg']:.1f} kg, {v['length_m']} m, "
                  f"to {v['max_depth_m']:.0f} m)")  # fmt: skip
        return {}
    return {"vehicles": vehicles}


def cmd_steady_glide(args: argparse.Namespace) -> dict[str, Any]:
    vehicle = sim_core.load_vehicle(args.vehicle)
    g = args.glide_angle_deg is not None, args.speed_mps is not None
    p = args.pitch_deg is not None
    b = args.net_buoyancy_kg is not None
    x = args.moving_mass_x_m is not None
    if g == (True, True) and not (p or b or x):
        kw = {"glide_angle_rad": _deg(args.glide_angle_deg), "speed_mps": args.speed_mps}
    elif p and b and not (any(g) or x):
        kw = {"pitch_rad": _deg(args.pitch_deg), "net_buoyancy_kg": args.net_buoyancy_kg}
    elif b and x and not (any(g) or p):
        kw = {"net_buoyancy_kg": args.net_buoyancy_kg, "moving_mass_x_m": args.moving_mass_x_m}
    else:
        raise UsageError(
            "options",
            " ".join(a for a in sys.argv[2:] if a.startswith("--")),
            "give exactly one of: --glide-angle-deg with --speed-mps; --pitch-deg with "
            "--net-buoyancy-kg; --net-buoyancy-kg with --moving-mass-x-m",
        )
    return sim_core.steady_glide(vehicle, environment=_environment(args), **kw).as_dict()


def cmd_steady_spiral(args: argparse.Namespace) -> dict[str, Any]:
    vehicle = sim_core.load_vehicle(args.vehicle)
    if (args.moving_mass_roll_deg is None) == (args.moving_mass_y_m is None):
        raise UsageError(
            "--moving-mass-roll-deg",
            args.moving_mass_roll_deg,
            "give --moving-mass-roll-deg (rotating mass) or --moving-mass-y-m (lateral mass)",
        )
    roll = (
        math.radians(args.moving_mass_roll_deg)
        if args.moving_mass_roll_deg is not None
        else args.moving_mass_y_m
    )
    s = sim_core.steady_spiral(
        vehicle,
        net_buoyancy_kg=args.net_buoyancy_kg,
        moving_mass_x_m=args.moving_mass_x_m,
        moving_mass_roll=roll,
        environment=_environment(args),
    )
    return s.as_dict()


def cmd_simulate(args: argparse.Namespace) -> dict[str, Any]:
    vehicle = sim_core.load_vehicle(args.vehicle)
    env = _environment(args)
    controls = Controls(
        net_buoyancy_kg=args.net_buoyancy_kg,
        moving_mass_x_m=args.moving_mass_x_m,
        moving_mass_y_m=args.moving_mass_y_m,
        moving_mass_roll_rad=_deg(args.moving_mass_roll_deg),
        thrust_n=args.thrust_n,
        thruster_angle_rad=_deg(args.thruster_angle_deg),
        elevator_rad=_deg(args.elevator_deg),
        rudder_rad=_deg(args.rudder_deg),
    )
    init = InitialState(
        position_ned_m=(0.0, 0.0, args.initial_depth_m),
        euler_rad=(0.0, math.radians(args.initial_pitch_deg), 0.0),
        velocity_body_mps=(args.initial_speed_mps, 0.0, 0.0),
    )
    traj = sim_core.simulate(
        vehicle, controls, args.duration_s, args.dt, env, init,
        record_dt=args.record_dt,
    )  # fmt: skip
    if args.out:
        traj.to_csv(args.out)
    result = summarize(traj, vehicle, env)
    result.pop("failure")
    if traj.failure:
        raise SimulationError(traj.failure, float(traj.t[-1]))
    return result


def cmd_demo(args: argparse.Namespace) -> dict[str, Any]:
    """A first look: each preset's steady dive on half its buoyancy, then a Slocum dive."""
    started = time.perf_counter()
    sim_core.simulate(sim_core.load_vehicle("slocum"), {}, 0.1)  # compiles or loads the core
    compile_s = time.perf_counter() - started
    rows = []
    for name in sim_core.list_vehicles():
        vehicle = sim_core.load_vehicle(name)
        env = Environment.constant(vehicle.reference_density)
        low, _ = vehicle.net_buoyancy_range_kg(vehicle.reference_density)
        error = ""
        for pitch_deg in (-25.0, -15.0, -10.0):  # the steepest dive its pitch mass reaches
            try:
                g = sim_core.steady_glide(
                    vehicle, pitch_rad=math.radians(pitch_deg), net_buoyancy_kg=low / 2,
                    environment=env,
                )  # fmt: skip
            except (GlideStationError, SimulationError) as e:
                error = str(e)
                continue
            rows.append({"vehicle": name, **g.as_dict()})
            break
        else:
            rows.append({"vehicle": name, "error": error})
    vehicle = sim_core.load_vehicle("slocum")
    env = Environment()
    traj = sim_core.simulate(
        vehicle,
        Controls(net_buoyancy_kg=-0.15, moving_mass_x_m=0.02),
        duration_s=600.0,
        dt=0.1,
        environment=env,
        record_dt=60.0,
    )
    final = summarize(traj, vehicle, env)
    if args.json:
        return {"compile_s": compile_s, "steady_glides": rows, "dive": final}
    print(f"Glide Station demo (numeric core ready in {compile_s:.1f} s)\n")
    print("Steady dives at 25° pitch (or the steepest the pitch mass reaches) on half of each")
    print("vehicle's buoyancy range:")
    for r in rows:
        if "error" in r:
            print(f"  {r['vehicle']:<11} {r['error']}")
            continue
        print(
            f"  {r['vehicle']:<11} pitch {r['pitch_deg']:6.1f}°  {r['speed_mps']:5.3f} m/s"
            f"  glide {r['glide_angle_deg']:6.1f}°"
            f"  net buoyancy {r['net_buoyancy_kg'] * 1000:7.1f} g"
            f"  mass at {r['moving_mass_x_m'] * 1000:6.1f} mm"
        )
    print(
        f"\nslocum, 10 min dive with -150 g and the battery 2 cm forward (TEOS-10 water):\n"
        f"  depth {final['depth_m']:.1f} m, {final['position_ned_m'][0]:.0f} m north, "
        f"speed {final['speed_mps']:.3f} m/s, pitch {final['pitch_deg']:.1f}°, "
        f"glide {final['glide_angle_deg']:.1f}°, energy {final['energy_used_j']:.0f} J\n"
        f"  {traj.steps} RK4 steps in {traj.wall_s * 1000:.0f} ms "
        f"({traj.steps / traj.wall_s:,.0f} steps/s)"
    )
    return {}


def cmd_schema(args: argparse.Namespace) -> dict[str, Any]:
    if args.kind == "mission":
        return Mission.model_json_schema(by_alias=True)
    return VehicleSpec.model_json_schema(by_alias=True)


def cmd_validate(args: argparse.Namespace) -> dict[str, Any]:
    resolved = resolve(load_mission(args.mission))
    check_fits(resolved)  # battery and limits, from the predictions
    m = resolved.mission
    return {
        "valid": True,
        "name": m.name,
        "vehicle": resolved.vehicle.name,
        "behaviours": [b.type for b in m.behaviours],
        "max_depth_m": resolved.max_depth_m,
    }


class _Progress:
    """A one-line progress bar on a terminal's stderr."""

    def __init__(self) -> None:
        self.enabled = sys.stderr.isatty()

    def __call__(self, t: float, horizon: float) -> None:
        if self.enabled:
            sys.stderr.write(f"\r  simulated {t / 3600:8.2f} h")
            sys.stderr.flush()

    def close(self) -> None:
        if self.enabled:
            sys.stderr.write("\n")


def cmd_plan(args: argparse.Namespace) -> dict[str, Any]:
    return plan_mission(resolve(load_mission(args.mission))).as_dict()


def cmd_run(args: argparse.Namespace) -> dict[str, Any]:
    resolved = resolve(load_mission(args.mission))
    speed = None if args.speed == "max" else float(args.speed.rstrip("x"))
    progress = _Progress()
    started = datetime.now(UTC)
    result = MissionRunner(
        resolved, dt=args.dt, record_dt=args.record_dt, speed_factor=speed, progress=progress,
        navigation=args.navigation, controller=args.controller,
    ).run()  # fmt: skip
    progress.close()
    if args.out:
        write_run(result, Path(args.out))
        from .exports import write_flown  # netCDF4 and the database models: only when asked

        write_flown(result, resolved.mission, started, Path(args.out))
    if args.plot:
        plot_run(result, Path(args.plot))
    summary = dict(result.summary)
    if not args.json:
        events = summary.pop("events")
        for k, v in summary.items():
            print(f"{k:>22}: {v:.6g}" if isinstance(v, float) else f"{k:>22}: {v}")
        print(f"{'events':>22}: {len(events)} (first ones below)")
        for e in events[:12]:
            print(f"{e['t_s']:>14.0f} s  {e['kind']:<10} {e['message']}")
        return {}
    return summary


def _port(text: str) -> int:
    if not text.isdigit() or not 0 <= int(text) <= 65535:
        raise argparse.ArgumentTypeError(f"a port is 0-65535, got {text!r}")
    return int(text)


def cmd_serve(args: argparse.Namespace) -> dict[str, Any]:
    from pydantic import ValidationError

    from server.app import serve  # the web stack loads for this command only

    try:
        serve(host=args.host, port=args.port)
    except ValidationError as e:  # a GLIDESTATION_* variable that does not parse
        err = e.errors()[0]
        field = "GLIDESTATION_" + "_".join(str(p) for p in err["loc"]).upper()
        value = "(hidden)" if field == "GLIDESTATION_TOKEN" else err.get("input")
        raise UsageError(field, value, err["msg"]) from None
    return {}


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="glidestation",
        description="Glide Station: mission planning, simulation and monitoring for gliders",
    )
    sub = parser.add_subparsers(dest="command", required=True)

    def add(
        name: str, func: Callable[[argparse.Namespace], dict[str, Any]], help_: str
    ) -> argparse.ArgumentParser:
        p = sub.add_parser(name, help=help_, description=help_)
        p.add_argument("--json", action="store_true", help="print one JSON object")
        p.set_defaults(func=func)
        return p

    add("vehicles", cmd_vehicles, "list the preset vehicles")
    add("demo", cmd_demo, "steady glides of the presets and a simulated Slocum dive")
    p = add("schema", cmd_schema, "print a JSON Schema")
    p.add_argument("kind", choices=["vehicle", "mission"])
    p = add("validate", cmd_validate, "check a mission file against its vehicle and environment")
    p.add_argument("mission", help="mission file (YAML or JSON)")
    p = add("plan", cmd_plan, "predict a mission's track, time and energy before flight")
    p.add_argument("mission", help="mission file (YAML or JSON)")
    p = add("run", cmd_run, "fly a mission in the full simulation")
    p.add_argument("mission", help="mission file (YAML or JSON)")
    p.add_argument("--speed", default="max", help="1, 10, 100 (times real time) or max")
    p.add_argument(
        "--out", help="directory for the trajectory, events, summary and NetCDF exports "
        "(run.nc: IOOS Glider DAC, run-og1.nc: OceanGliders OG1)",
    )  # fmt: skip
    p.add_argument("--plot", help="PNG file with depth, pitch, speed, buoyancy, battery, track")
    p.add_argument("--dt", type=_finite, help="physics step (default: the vehicle's)")
    p.add_argument("--record-dt", type=_finite, default=1.0, help="trajectory row interval")
    p.add_argument(
        "--navigation", choices=["truth", "dead_reckoning"], default="truth",
        help="fly on the simulated state, or on the vehicle's own sensors",
    )  # fmt: skip
    p.add_argument(
        "--controller", choices=["pid", "backstepping"], default="pid",
        help="hover and propelled loops: the default or the adaptive backstepping design",
    )  # fmt: skip

    batch_cli.add_commands(add)

    p = sub.add_parser(
        "serve", help="run the REST API service",
        description="run the REST API service (settings from GLIDESTATION_* variables)",
    )  # fmt: skip
    p.add_argument("--host", help="address to bind (default 127.0.0.1)")
    p.add_argument("--port", type=_port, help="port to listen on (default 8000)")
    p.set_defaults(func=cmd_serve)

    def vehicle_opts(p: argparse.ArgumentParser) -> None:
        p.add_argument("--vehicle", required=True, help="preset name or vehicle file")
        p.add_argument(
            "--water-density-kgm3", type=_finite, help="constant density instead of TEOS-10"
        )
        p.add_argument("--net-buoyancy-kg", type=_finite, help="ρV − m, positive rises")
        p.add_argument(
            "--moving-mass-x-m", type=_finite, help="pitch mass position along its travel"
        )

    p = add("steady-glide", cmd_steady_glide, "solve a steady wings-level glide")
    vehicle_opts(p)
    p.add_argument("--glide-angle-deg", type=_finite, help="flight-path angle, negative diving")
    p.add_argument("--speed-mps", type=_finite)
    p.add_argument("--pitch-deg", type=_finite)

    p = add("steady-spiral", cmd_steady_spiral, "solve a steady spiral")
    vehicle_opts(p)
    p.add_argument("--moving-mass-roll-deg", type=_finite, help="rotation of the roll mass")
    p.add_argument("--moving-mass-y-m", type=_finite, help="lateral position of the roll mass")

    p = add("simulate", cmd_simulate, "simulate held actuator commands")
    vehicle_opts(p)
    p.add_argument("--moving-mass-y-m", type=_finite)
    p.add_argument("--moving-mass-roll-deg", type=_finite)
    p.add_argument("--thrust-n", type=_finite)
    p.add_argument("--thruster-angle-deg", type=_finite)
    p.add_argument("--elevator-deg", type=_finite)
    p.add_argument("--rudder-deg", type=_finite)
    p.add_argument("--duration-s", type=_finite, required=True)
    p.add_argument("--dt", type=_finite, default=0.1)
    p.add_argument("--record-dt", type=_finite, help="CSV row interval (default every step)")
    p.add_argument("--current-ned-mps", type=_parse_vector, help="uniform current N,E,D")
    p.add_argument("--initial-depth-m", type=_finite, default=0.0)
    p.add_argument("--initial-pitch-deg", type=_finite, default=0.0)
    p.add_argument("--initial-speed-mps", type=_finite, default=0.0)
    p.add_argument("--out", help="write the trajectory as CSV")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        result = args.func(args)
    except MissionError as e:
        print(f"glidestation {args.command}: invalid mission:", file=sys.stderr)
        for issue in e.issues:
            print(f"  {issue.path}: {issue.reason} (got {issue.value!r})", file=sys.stderr)
        if getattr(args, "json", False):
            print(json.dumps({"valid": False, "issues": [i.as_dict() for i in e.issues]}))
        return 2
    except GlideStationError as e:
        print(f"glidestation {args.command}: error: {e}", file=sys.stderr)
        return 2
    except SimulationError as e:
        print(f"glidestation {args.command}: run failed: {e}", file=sys.stderr)
        return 1
    if result:
        _print(result, args.json)
    return 0


def entry() -> int:
    """Console entry point: a closed pipe (``| head``) ends quietly."""
    try:
        return main()
    except BrokenPipeError:
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0


if __name__ == "__main__":
    sys.exit(entry())
