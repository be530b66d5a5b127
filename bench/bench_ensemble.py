"""Benchmark: a 200-member ensemble of a 6-hour Slocum mission on Dask, 1 worker against 2.

Prints members per minute on a local cluster of one worker process and of two, the speed-up
(target >= 1.7x on 2 cores), and the overhead per member against the same members run in a
plain loop in this process. The clusters are started (and the numeric core loaded in each
worker) before timing; members are the same in every run (same ensemble seed).

``--summary-polls``: instead, what one ``GET /ensembles/{id}/results`` poll of a running
1000-member ensemble costs the server, side by side: the summary aggregated from the member
rows in the database (as every poll did before) and from the members the job keeps in memory,
after a member has arrived and between arrivals (then it is kept).

    python bench/bench_ensemble.py [--members 200] [--summary-polls]
"""

from __future__ import annotations

import argparse
import copy
import json
import tempfile
import time
from collections.abc import Callable
from functools import partial
from pathlib import Path
from typing import Any

from missions.perturbation import Perturbations
from server.batch_jobs import RunningResults, ensemble_summary
from server.batch_tasks import Work, ensemble_work
from server.dask_cluster import TaskBatch, close, connect
from server.db import Database, migrate
from server.db.models import EnsembleMemberRecord, EnsembleRecord
from sim_core.vehicle import read_vehicle_document

TARGET_SPEEDUP = 1.7

# about six hours: 8.8 km north at the Slocum's 0.3 m/s, 0-100 m yo-yos, in a perturbed current
MISSION: dict[str, Any] = {
    "name": "Slocum 6-hour leg",
    "vehicle": "slocum",
    "origin": {"lat_deg": 40.0, "lon_deg": -70.0},
    "environment": {"current": {"velocity_ned_mps": [[[0.0, 0.05, 0.0]]]}},
    "behaviours": [
        {
            "type": "goto",
            "capture_radius_m": 100,
            "profile": {"top_depth_m": 5, "bottom_depth_m": 100},
            "waypoints": [{"north_m": 4400, "east_m": 0}, {"north_m": 8800, "east_m": 0}],
        }
    ],
    "surfacing": {"every_yos": 4},
}
PERTURBATIONS = Perturbations.model_validate(
    {
        "current": {"scale": {"dist": "normal", "mean": 1.0, "std": 0.3}},
        "vehicle": {"drag_scale": {"dist": "normal", "mean": 1.0, "std": 0.05}},
        "start": {"north_m": {"dist": "normal", "std": 20.0}},
    }
)


def on_cluster(workers: int, work: Work) -> float:
    """Wall time of every member on a local cluster of ``workers`` processes (warmed up)."""
    client = connect(None, workers)
    try:
        # load the compiled core in every worker before the clock starts
        client.run(lambda: work.run(0))
        start = time.perf_counter()
        results = [r for _, r in TaskBatch(client, work, f"bench{workers}").results()]
        wall = time.perf_counter() - start
    finally:
        close(client)
    failed = [r["error"] for r in results if r["status"] == "error"]
    assert len(results) == len(work) and not failed, failed
    return wall


def _ms(call: Callable[[], Any], repeat: int = 3) -> float:
    """The best of ``repeat`` wall times of ``call``, in ms."""
    best = float("inf")
    for _ in range(repeat):
        start = time.perf_counter()
        call()
        best = min(best, time.perf_counter() - start)
    return 1000 * best


def summary_polls(n: int = 1000, flown: int = 10) -> None:
    """One results poll of a running ``n``-member ensemble: from the database against memory.

    ``flown`` members are flown for real and repeated (new index and seed) up to ``n``: the
    cost of a poll is in the number and size of the members, not in their differences."""
    vehicle = read_vehicle_document("slocum")
    work = ensemble_work(vehicle, MISSION, PERTURBATIONS, 0, n)
    real = [work.run(key) for key, _ in work.tasks[:flown]]
    members = []
    for i in range(n):
        m = copy.deepcopy(real[i % flown])
        m["index"], m["seed"] = i, i
        members.append(m)
    with tempfile.TemporaryDirectory() as tmp:
        db = Database(f"sqlite:///{Path(tmp) / 'bench.sqlite'}")
        migrate(db.engine)
        with db.sessions.begin() as s:
            record = EnsembleRecord(mission=MISSION, vehicle=vehicle, perturbations={},
                                    members=n, seed=0, status="running", done=n)  # fmt: skip
            s.add(record)
            s.flush()
            s.add_all(EnsembleMemberRecord(ensemble_id=record.id, index=m["index"],
                                           seed=m["seed"], status=m["status"], result=m)
                      for m in members)  # fmt: skip
            ensemble_id = record.id
        rows: list[tuple[str, float, float, float]] = []
        for corridors in (True, False):
            with db.sessions() as session:
                record = session.get(EnsembleRecord, ensemble_id)
                before = _ms(partial(ensemble_summary, session, record, corridors))
            running = RunningResults()  # as the job keeps them: n - 1 members, summary asked
            for m in members[:-1]:
                running.add(m)
            running.summary(corridors)
            running.add(members[-1])
            arrived = _ms(partial(running.summary, corridors), repeat=1)  # aggregates again
            kept = _ms(partial(running.summary, corridors))
            rows.append((f"corridors={str(corridors).lower()}", before, arrived, kept))
        db.dispose()
    size = len(json.dumps(members[0])) / 1000
    print(f"summary of a running ensemble: {n} members ({size:.1f} kB each as JSON), one poll")
    print(f"{'':18}{'from the database':>20}{'memory, 1 new':>16}{'memory, kept':>16}")
    for label, before, arrived, kept in rows:
        print(f"{label:18}{before:17.1f} ms{arrived:13.1f} ms{1000 * kept:13.1f} µs")
        print(f"{'':18}{'':>20}{before / arrived:14.1f}x{before / kept:14.0f}x  faster")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--members", type=int, default=200)
    parser.add_argument("--summary-polls", action="store_true")
    args = parser.parse_args()
    if args.summary_polls:
        summary_polls()
        return
    vehicle = read_vehicle_document("slocum")
    work = ensemble_work(vehicle, MISSION, PERTURBATIONS, 0, args.members)
    work.run(0)  # warm this process too
    start = time.perf_counter()
    sim_s = sum(work.run(key)["duration_s"] for key, _ in work.tasks)
    loop = time.perf_counter() - start
    one = on_cluster(1, work)
    two = on_cluster(2, work)
    n = args.members
    print(f"ensemble: {n} members, mean simulated {sim_s / n / 3600:.2f} h each")
    print(f"plain loop:  {loop:8.2f} s   {60 * n / loop:8.1f} members/min")
    print(f"1 worker:    {one:8.2f} s   {60 * n / one:8.1f} members/min")
    print(f"2 workers:   {two:8.2f} s   {60 * n / two:8.1f} members/min")
    speedup = one / two
    print(f"speed-up 2 vs 1 worker: {speedup:.2f}x (target >= {TARGET_SPEEDUP}x: "
          f"{'met' if speedup >= TARGET_SPEEDUP else 'MISSED'})")  # fmt: skip
    print(f"overhead per member on 1 worker vs the loop: {1000 * (one - loop) / n:+.1f} ms "
          f"({100 * (one - loop) / loop:+.1f} %)")  # fmt: skip


if __name__ == "__main__":
    main()
