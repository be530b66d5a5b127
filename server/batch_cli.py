"""``glidestation ensemble`` and ``glidestation sweep``: many simulations on Dask from the shell.

Both run on a local cluster of worker processes unless ``--scheduler tcp://host:port`` (or
``GLIDESTATION_DASK_SCHEDULER``) names one, show a progress bar on a terminal, and write their
results into ``--out``: members.csv, summary.json and ensemble.nc for an ensemble; points.csv,
results.json and the spec's PNG figures for a sweep.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

from missions.ensemble import aggregate, members_csv
from missions.perturbation import Perturbations
from missions.sweep import load_sweep, rows_csv
from missions.sweep_plot import plot_sweep
from missions.validation import load_mission, resolve
from sim_core.documents import parse_document
from sim_core.errors import GlideStationError
from sim_core.vehicle import read_vehicle_document

from .batch_tasks import Work, ensemble_work, sweep_work
from .ensemble_netcdf import write_ensemble_netcdf
from .settings import Settings

Add = Callable[[str, Callable[[argparse.Namespace], dict[str, Any]], str], argparse.ArgumentParser]


class ProgressBar:
    """``[#####.....] 37/200 (2 failed)`` on a terminal's stderr."""

    WIDTH = 30

    def __init__(self, total: int, what: str) -> None:
        self.total = total
        self.what = what
        self.done = 0
        self.failed = 0
        self.enabled = sys.stderr.isatty()

    def step(self, failed: bool) -> None:
        self.done += 1
        self.failed += failed
        if not self.enabled:
            return
        filled = int(self.WIDTH * self.done / max(self.total, 1))
        bar = "#" * filled + "." * (self.WIDTH - filled)
        more = f" ({self.failed} failed)" if self.failed else ""
        sys.stderr.write(f"\r  [{bar}] {self.done}/{self.total} {self.what}{more}")
        sys.stderr.flush()

    def close(self) -> None:
        if self.enabled:
            sys.stderr.write("\n")


def _run(args: argparse.Namespace, work: Work, what: str) -> list[dict[str, Any]]:
    """Every task on the cluster, results as they finish; a task that raised is a failure."""
    from .dask_cluster import TaskBatch, close, connect  # Dask loads for these commands only

    settings = Settings()  # GLIDESTATION_DASK_SCHEDULER / _WORKERS when no option is given
    client = connect(
        args.scheduler or settings.dask_scheduler, args.workers or settings.dask_workers
    )
    bar = ProgressBar(len(work), what)
    out = []
    try:
        for _, record in TaskBatch(client, work, what).results():
            out.append(record)
            bar.step(record.get("error") is not None)
    finally:
        bar.close()
        close(client)
    return out


def _perturbations(path: str | None) -> Perturbations:
    if path is None:
        return Perturbations()
    try:
        doc = parse_document(Path(path).read_text(encoding="utf-8"), path)
    except OSError as e:
        raise GlideStationError("--perturbations", path, f"cannot read: {e.strerror}") from None
    except GlideStationError as e:
        raise GlideStationError("--perturbations", path, e.message) from None
    try:
        return Perturbations.model_validate(doc)
    except ValueError as e:
        err = e.errors()[0]  # type: ignore[attr-defined]
        where = ".".join(str(x) for x in err["loc"])
        raise GlideStationError(f"perturbations.{where}", err.get("input"), err["msg"]) from None


def cmd_ensemble(args: argparse.Namespace) -> dict[str, Any]:
    mission = load_mission(args.mission)
    resolved = resolve(mission)  # the base mission must fly before members are spent on it
    vehicle_doc = read_vehicle_document(mission.vehicle)
    doc = mission.model_dump(mode="json", by_alias=True, exclude_unset=True)
    work = ensemble_work(vehicle_doc, doc, _perturbations(args.perturbations), args.seed,
                         args.members)  # fmt: skip
    members = _run(args, work, "members")
    summary = aggregate(members)
    summary["mission"] = resolved.mission.name
    summary["seed"] = args.seed
    if args.out:
        out = Path(args.out)
        out.mkdir(parents=True, exist_ok=True)
        (out / "members.csv").write_text(members_csv(members), encoding="utf-8")
        (out / "summary.json").write_text(json.dumps(summary, indent=1), encoding="utf-8")
        write_ensemble_netcdf(out / "ensemble.nc", members, summary)
    brief = {k: summary[k] for k in ("members", "flown", "status", "abort_rate", "abort_reasons")}
    brief["errors"] = [e["error"] for e in summary["errors"]]
    for key in ("duration_s", "energy_j", "dives"):
        s = summary[key]
        brief[key] = {k: s[k] for k in ("mean", "p5", "p50", "p95") if k in s}
    brief["arrival_p50_s"] = [a.get("p50") for a in summary["arrival_s"]]
    if summary["dock"]["members"]:
        brief["dock_success_rate"] = summary["dock"]["success_rate"]
    return brief


def cmd_sweep(args: argparse.Namespace) -> dict[str, Any]:
    plan = load_sweep(args.spec)
    results = _run(args, sweep_work(plan), "points")
    results.sort(key=lambda r: r["index"])
    figures: list[str] = []
    if args.out:
        out = Path(args.out)
        out.mkdir(parents=True, exist_ok=True)
        (out / "points.csv").write_text(rows_csv(plan.spec, results), encoding="utf-8")
        (out / "results.json").write_text(json.dumps(results, indent=1), encoding="utf-8")
        figures = [str(p) for p in plot_sweep(plan.spec, results, out)]
    errors = [r for r in results if r["error"]]
    return {
        "sweep": plan.spec.name,
        "points": len(results),
        "failed": len(errors),
        "first_errors": [f"{r['point']}: {r['error']}" for r in errors[:3]],
        "figures": figures,
    }


def add_commands(add: Add) -> None:
    """The two commands on the ``glidestation`` parser."""

    def cluster(p: argparse.ArgumentParser) -> None:
        p.add_argument("--scheduler", help="Dask scheduler, tcp://host:port (default: local)")
        p.add_argument("--workers", type=_positive, help="local cluster size (default: CPUs)")
        p.add_argument("--out", help="directory for the results")

    p = add("ensemble", cmd_ensemble, "fly a Monte-Carlo ensemble of a mission on Dask")
    p.add_argument("mission", help="mission file (YAML or JSON)")
    p.add_argument("--members", type=_positive, required=True, help="number of members")
    p.add_argument("--perturbations", help="YAML/JSON file of the perturbations to draw")
    p.add_argument("--seed", type=_non_negative, default=0, help="ensemble seed")
    cluster(p)
    p = add("sweep", cmd_sweep, "evaluate a parameter sweep on Dask and plot it")
    p.add_argument("spec", help="sweep spec file (YAML or JSON)")
    cluster(p)


def _positive(text: str) -> int:
    if not text.isdigit() or int(text) < 1:
        raise argparse.ArgumentTypeError(f"a positive whole number, got {text!r}")
    return int(text)


def _non_negative(text: str) -> int:
    if not text.isdigit():
        raise argparse.ArgumentTypeError(f"a whole number ≥ 0, got {text!r}")
    return int(text)
