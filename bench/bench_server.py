"""Benchmark of the service on loopback: request latency under load, and live-frame fan-out.

Starts ``glidestation serve`` on a fresh data directory, then

1. latency: ``--clients`` concurrent clients (default 50) each send requests back to back,
   ``GET /runs/{id}`` (the status of a live run) and ``POST /missions/validate`` (schema,
   vehicle, environment and the planner's battery check), measured separately;
   p50/p99/max per endpoint. Target: p99 <= 50 ms.
2. fan-out: ``--runs`` live runs (default 10) at 100x, and ``--subscribers`` WebSocket
   clients (default 20) each following every run at ``--rate-hz`` (default 20): frames
   delivered per second against frames asked for, and the server's CPU (user+system from
   /proc) over the window with the subscribers, next to the same window without them (the
   runs' own simulation). Target: fan-out under 1 core.

    python bench/bench_server.py [--clients 50] [--requests 40] [--runs 10] [--subscribers 20]
"""

from __future__ import annotations

import argparse
import asyncio
import json
import os
import socket
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import httpx
import websockets
import yaml

ROOT = Path(__file__).resolve().parent.parent
TOKEN = "bench-token-0123456789abcdef"
HEADERS = {"Authorization": f"Bearer {TOKEN}"}
TARGET_P99_MS = 50.0
LONG = "slocum_route"  # hours of simulated time: stays live through the fan-out window


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def start_server(data_dir: Path, max_runs: int) -> tuple[subprocess.Popen, str]:
    port = _free_port()
    env = {k: v for k, v in os.environ.items() if not k.startswith("GLIDESTATION_")}
    env.update(
        GLIDESTATION_DATA_DIR=str(data_dir), GLIDESTATION_TOKEN=TOKEN,
        GLIDESTATION_MAX_CONCURRENT_RUNS=str(max_runs),
    )  # fmt: skip
    log = (data_dir.parent / "server.log").open("w")
    proc = subprocess.Popen(
        [sys.executable, "-m", "server.cli", "serve", "--port", str(port)],
        cwd=ROOT, env=env, stdout=log, stderr=subprocess.STDOUT,
    )  # fmt: skip
    url = f"http://127.0.0.1:{port}"
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        try:
            if httpx.get(f"{url}/api/v1/health", timeout=1).status_code == 200:
                return proc, url
        except httpx.TransportError:
            time.sleep(0.1)
    proc.kill()
    raise SystemExit("the server did not answer /health within 60 s")


def cpu_s(pid: int) -> float:
    """User + system CPU seconds of a process so far."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def example(name: str) -> dict:
    return yaml.safe_load((ROOT / "missions" / "examples" / f"{name}.yaml").read_text())


def percentiles(ms: list[float]) -> str:
    q = statistics.quantiles(ms, n=100, method="inclusive")
    return f"p50 {q[49]:6.1f} ms  p99 {q[98]:6.1f} ms  max {max(ms):6.1f} ms  (n={len(ms)})"


async def latency(
    url: str, run_id: int, clients: int, per_client: int, interval_s: float | None
) -> dict[str, list]:
    """Latencies by endpoint; each client sends back to back (``interval_s`` None: the server
    saturated) or one request every ``interval_s`` (clients as users, arriving spread out)."""
    mission = example("slocum_route")
    limits = httpx.Limits(max_connections=clients, max_keepalive_connections=clients)
    out: dict[str, list[float]] = {"GET /runs/{id}": [], "POST /missions/validate": []}
    async with httpx.AsyncClient(base_url=f"{url}/api/v1", limits=limits, timeout=30) as c:

        async def client(k: int) -> None:
            if interval_s is not None:
                await asyncio.sleep(interval_s * k / clients)
            t_next = time.perf_counter()
            for i in range(per_client):
                if interval_s is not None:
                    t_next += interval_s
                    await asyncio.sleep(max(0.0, t_next - time.perf_counter()))
                if (i + k) % 2:
                    key, call = "GET /runs/{id}", c.get(f"/runs/{run_id}")
                else:
                    key, call = (
                        "POST /missions/validate",
                        c.post("/missions/validate", json=mission),
                    )
                t0 = time.perf_counter()
                r = await call
                out[key].append((time.perf_counter() - t0) * 1e3)
                r.raise_for_status()

        await asyncio.gather(*(client(k) for k in range(clients)))
    return out


async def fan_out(
    url: str, runs: list[int], subscribers: int, rate_hz: float, window_s: float
) -> tuple[int, float]:
    """Frames received by all subscribers in the window, and the window's length."""
    ws_url = url.replace("http://", "ws://")
    counts = [0]
    start = asyncio.Event()
    stop = time.monotonic() + window_s + 2.0

    async def follow(run_id: int) -> None:
        uri = f"{ws_url}/api/v1/runs/{run_id}/stream?rate_hz={rate_hz}&token={TOKEN}"
        async with websockets.connect(uri, max_queue=None) as ws:
            while time.monotonic() < stop:
                json.loads(await ws.recv())
                if start.is_set():
                    counts[0] += 1

    tasks = [asyncio.ensure_future(follow(r)) for r in runs for _ in range(subscribers)]
    await asyncio.sleep(2.0)  # every connection open and flowing
    start.set()
    t0 = time.monotonic()
    await asyncio.sleep(window_s)
    got, elapsed = counts[0], time.monotonic() - t0
    failed = [r for r in await asyncio.gather(*tasks, return_exceptions=True) if r is not None]
    if failed:
        print(f"  {len(failed)} subscribers failed, the first with {failed[0]!r}")
    return got, elapsed


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--clients", type=int, default=50)
    ap.add_argument("--requests", type=int, default=40, help="per client")
    ap.add_argument("--interval-s", type=float, default=1.0, help="spread-out clients' period")
    ap.add_argument("--runs", type=int, default=10)
    ap.add_argument("--subscribers", type=int, default=20)
    ap.add_argument("--rate-hz", type=float, default=20.0)
    ap.add_argument("--window-s", type=float, default=10.0)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        proc, url = start_server(Path(tmp) / "data", max_runs=args.runs + 1)
        try:
            with httpx.Client(base_url=f"{url}/api/v1", headers=HEADERS, timeout=60) as c:
                mission_id = c.post("/missions", json=example(LONG)).json()["id"]
                # 100x: a control update (a new frame) every 40 ms of wall time, so each
                # stream has a new frame at every one of its 20 Hz ticks
                runs = [c.post(f"/missions/{mission_id}/runs", json={"speed": 100}).json()["id"]
                        for _ in range(args.runs)]  # fmt: skip
                time.sleep(2.0)  # the runs are flying
            print(f"server: {url}, {args.runs} live runs of {LONG} at 100x")

            print(
                f"\nlatency, {args.clients} concurrent clients (target p99 <= {TARGET_P99_MS} ms)"
            )
            spread = f"one request per {args.interval_s:g} s each"
            for interval, how in ((None, "back to back"), (args.interval_s, spread)):
                t0 = time.perf_counter()
                res = asyncio.run(latency(url, runs[0], args.clients, args.requests, interval))
                rate = args.clients * args.requests / (time.perf_counter() - t0)
                print(f" {how}: {rate:.0f} requests/s served")
                for key, ms in res.items():
                    p99 = statistics.quantiles(ms, n=100, method="inclusive")[98]
                    verdict = "met" if p99 <= TARGET_P99_MS else "MISSED"
                    print(f"  {key:24s} {percentiles(ms)}  target {verdict}")

            c0 = cpu_s(proc.pid)
            time.sleep(args.window_s)
            idle = (cpu_s(proc.pid) - c0) / args.window_s
            c0 = cpu_s(proc.pid)
            got, elapsed = asyncio.run(
                fan_out(url, runs, args.subscribers, args.rate_hz, args.window_s)
            )
            busy = (cpu_s(proc.pid) - c0) / (elapsed + 2.0)
            asked = args.runs * args.subscribers * args.rate_hz
            print(f"\nfan-out: {args.runs} runs x {args.subscribers} subscribers at "
                  f"{args.rate_hz:g} Hz = {asked:.0f} frames/s asked")  # fmt: skip
            print(f"  delivered {got / elapsed:8.0f} frames/s ({got / elapsed / asked:.0%})")
            print(f"  server CPU: {busy:.2f} cores with subscribers, {idle:.2f} without "
                  f"(runs alone); fan-out {busy - idle:.2f} cores (target < 1: "
                  f"{'met' if busy - idle < 1 else 'MISSED'})")  # fmt: skip
        finally:
            proc.kill()
            proc.wait()


if __name__ == "__main__":
    main()
