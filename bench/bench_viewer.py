"""Benchmark of the 3D viewer: many live runs to many viewer clients through the relay.

Starts ``glidestation serve`` on a fresh data directory with ``--runs`` live runs (default 20)
at 10x, then connects ``--clients`` viser clients (default 10) to ``/viewer`` through the
public port, as browsers do, for ``--window-s`` seconds, and reports side by side:

- the server's CPU (user+system from /proc) with the clients, next to the same window before
  they connected (the runs' simulation plus the viewer posing every run);
- bytes per second each client receives (target < 100 KiB/s);
- the latency from viser sending a batch of messages to a client receiving it (both read the
  same monotonic clock), p50/p99; a frame waits at most one viewer period (1/25 s) in the run's
  slot before that, so sim → browser is at most this plus 40 ms (target p99 < 150 ms);
- vehicle poses per second per client (every run moving at the viewer's rate).

    python bench/bench_viewer.py [--runs 20] [--clients 10] [--window-s 20]
"""

from __future__ import annotations

import argparse
import asyncio
import statistics
import tempfile
import time
from pathlib import Path

import httpx
import msgspec
import viser
import websockets
import zstandard
from bench_server import HEADERS, LONG, TOKEN, cpu_s, example, start_server

TARGET_KIB_S = 100.0
TARGET_P99_MS = 150.0
VIEWER_PERIOD_MS = 40.0


class Client:
    """One viewer client's counts."""

    def __init__(self) -> None:
        self.bytes = 0
        self.poses = 0
        self.latency_ms: list[float] = []


async def follow(url: str, client: Client, until: float) -> None:
    zstd = zstandard.ZstdDecompressor()
    protocol = f"viser-v{viser.__version__}"
    async with websockets.connect(url, subprotocols=[protocol], max_size=None) as ws:
        while (left := until - time.monotonic()) > 0:
            try:
                raw = await asyncio.wait_for(ws.recv(), timeout=left)
            except TimeoutError:
                break
            now = time.perf_counter()
            client.bytes += len(raw)
            size = int.from_bytes(raw[8:16], "little")
            batch = msgspec.msgpack.decode(zstd.decompress(raw[16 : 16 + size]))
            client.latency_ms.append((now - batch["timestampSec"]) * 1000.0)
            client.poses += sum(
                m["type"] == "SetPositionMessage" and m["name"].endswith("/vehicle")
                for m in batch["messages"]
            )


def percentile(values: list[float], q: float) -> float:
    values = sorted(values)
    return values[min(len(values) - 1, int(q * len(values)))]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--runs", type=int, default=20)
    ap.add_argument("--clients", type=int, default=10)
    ap.add_argument("--window-s", type=float, default=20.0)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        proc, url = start_server(Path(tmp) / "data", args.runs)
        try:
            with httpx.Client(base_url=f"{url}/api/v1", headers=HEADERS, timeout=60) as http:
                mission = http.post("/missions", json=example(LONG)).json()["id"]
                for _ in range(args.runs):
                    r = http.post(f"/missions/{mission}/runs", json={"speed": 10})
                    r.raise_for_status()
            time.sleep(3.0)  # every run in the scene
            c0 = cpu_s(proc.pid)
            time.sleep(args.window_s)
            without = (cpu_s(proc.pid) - c0) / args.window_s
            clients = [Client() for _ in range(args.clients)]
            ws_url = url.replace("http://", "ws://") + f"/viewer?token={TOKEN}"
            start = time.monotonic()
            settle = 3.0  # the scene's replay to a new client is not the steady state

            async def all_clients() -> None:
                await asyncio.gather(*(
                    follow(ws_url, c, start + settle + args.window_s) for c in clients
                ))  # fmt: skip

            async def measured() -> None:
                task = asyncio.ensure_future(all_clients())
                await asyncio.sleep(settle)
                for c in clients:
                    c.bytes, c.poses, c.latency_ms = 0, 0, []
                nonlocal c1
                c1 = cpu_s(proc.pid)
                await task

            c1 = 0.0
            asyncio.run(measured())
            with_clients = (cpu_s(proc.pid) - c1) / args.window_s
        finally:
            proc.kill()
            proc.wait()
    kib = [c.bytes / 1024 / args.window_s for c in clients]
    lat = [x for c in clients for x in c.latency_ms]
    poses = [c.poses / args.window_s for c in clients]
    p99 = percentile(lat, 0.99)
    print(f"{args.runs} runs at 10x, {args.clients} viewer clients, {args.window_s:g} s window")
    print(f"server CPU, cores: {without:.2f} without clients, {with_clients:.2f} with "
          f"(ratio {with_clients / max(without, 1e-9):.2f})")  # fmt: skip
    print(f"per client: {statistics.mean(kib):.1f} KiB/s mean, {max(kib):.1f} max "
          f"(target < {TARGET_KIB_S:g}; ratio {max(kib) / TARGET_KIB_S:.2f})")  # fmt: skip
    print(
        f"send -> receive latency: p50 {percentile(lat, 0.5):.1f} ms, p99 {p99:.1f} ms; "
        f"sim -> browser at most p99 + {VIEWER_PERIOD_MS:g} = {p99 + VIEWER_PERIOD_MS:.1f} ms "
        f"(target {TARGET_P99_MS:g}; ratio {(p99 + VIEWER_PERIOD_MS) / TARGET_P99_MS:.2f})"
    )
    print(f"vehicle poses per client: {statistics.mean(poses):.0f}/s "
          f"({statistics.mean(poses) / args.runs:.1f} Hz per run)")  # fmt: skip


if __name__ == "__main__":
    main()
