"""The live WebSocket stream over real sockets: a ``glidestation serve`` subprocess and the
``websockets`` client.

A 10x run streamed at 5 Hz gets frames at about that rate with sim time advancing and a final
frame with the final status, then a normal close; a client that reads nothing for a while does
not slow the run; a missing or wrong token, a bad rate and an unknown run are refused with a
close code and a reason.
"""

from __future__ import annotations

import json
import time
from itertools import pairwise

import httpx
import pytest
from server_harness import TOKEN, Server, example
from websockets.exceptions import ConnectionClosed
from websockets.sync.client import ClientConnection, connect

from server.client import GlideStation
from server.telemetry import COLUMNS

SHORT = "hsug_pool"  # 86 s of simulated time, one control update a second: ~9 s at 10x
SPEED = 10


def _url(server: Server, run_id: int, **params: object) -> str:
    query = "&".join(f"{k}={v}" for k, v in params.items())
    return f"ws{server.url.removeprefix('http')}/api/v1/runs/{run_id}/stream?{query}"


def _refusal(ws: ClientConnection) -> tuple[int, str]:
    with pytest.raises(ConnectionClosed) as closed:
        ws.recv(timeout=10)
    assert closed.value.rcvd is not None
    return closed.value.rcvd.code, closed.value.rcvd.reason


def _until_closed(ws: ClientConnection) -> list[dict]:
    frames = []
    with pytest.raises(ConnectionClosed) as closed:
        while True:
            frames.append(json.loads(ws.recv(timeout=30)))
    assert closed.value.rcvd is not None and closed.value.rcvd.code == 1000
    return frames


@pytest.fixture()
def live_run(gs: GlideStation) -> int:
    mission_id = gs.create_mission(example(SHORT))["id"]
    return gs.start_run(mission_id, speed=SPEED)["id"]


def test_frames_at_the_clients_rate(server: Server, gs: GlideStation, live_run: int) -> None:
    frames, arrived = [], []
    url = _url(server, live_run, rate_hz=5, token=TOKEN)
    with connect(url) as ws, pytest.raises(ConnectionClosed) as closed:
        while True:
            frames.append(json.loads(ws.recv(timeout=30)))
            arrived.append(time.monotonic())
    assert closed.value.rcvd is not None and closed.value.rcvd.code == 1000
    assert closed.value.rcvd.reason == "the run is completed"
    final, live = frames[-1], frames[:-1]
    assert final["status"] == "completed" and final["progress"] == 1.0
    assert final["status"] == gs.run_status(live_run)["status"]
    assert len(live) > 20
    rate = (len(arrived) - 2) / (arrived[-2] - arrived[0])
    assert 3.5 <= rate <= 6.0, rate
    t = [f["t_s"] for f in live]
    assert all(b > a for a, b in pairwise(t))
    # 10x at 5 Hz: about 2 s of sim time between frames
    assert 1.2 <= (t[-1] - t[0]) / (len(t) - 1) <= 3.0
    assert set(COLUMNS) <= final.keys() and {"status", "progress", "events"} <= final.keys()
    assert all(f["status"] == "running" for f in live)
    events = [e for f in frames for e in f["events"]]
    assert events and all(b["t_s"] >= a["t_s"] for a, b in pairwise(events))
    assert len(events) == len(gs.run_status(live_run)["events"])  # each sent once


def test_a_client_that_reads_nothing_does_not_slow_the_run(
    server: Server, gs: GlideStation, live_run: int
) -> None:
    headers = {"Authorization": f"Bearer {TOKEN}"}
    with connect(_url(server, live_run, rate_hz=50), additional_headers=headers) as ws:
        first = json.loads(ws.recv(timeout=10))
        t0, wall0 = gs.run_status(live_run)["sim_time_s"], time.monotonic()
        time.sleep(3)
        t1, wall1 = gs.run_status(live_run)["sim_time_s"], time.monotonic()
        assert (t1 - t0) / (wall1 - wall0) == pytest.approx(SPEED, rel=0.25)
        assert first["status"] == "running"
        gs.stop_run(live_run)
        frames = _until_closed(ws)  # what it had not read, then the final frame
    assert frames[-1]["status"] == "stopped"


def test_stream_of_a_finished_run_is_its_final_frame(server: Server, gs: GlideStation) -> None:
    mission_id = gs.create_mission(example(SHORT))["id"]
    run = gs.wait_for_run(gs.start_run(mission_id, speed="max")["id"], timeout=60)
    with connect(_url(server, run["id"], token=TOKEN)) as ws:
        frame = json.loads(ws.recv(timeout=10))
        code, _ = _refusal(ws)
    assert code == 1000 and frame["status"] == run["status"] == "completed"
    assert frame["t_s"] == pytest.approx(run["summary"]["duration_s"], abs=1.0)
    assert set(COLUMNS) <= frame.keys()


@pytest.mark.parametrize("token", [None, "wrong-token-0123456789"])
def test_missing_or_wrong_token_refused(
    server: Server, gs: GlideStation, token: str | None
) -> None:
    run_id = gs.runs()["items"][0]["id"] if gs.runs()["items"] else 1
    params = {} if token is None else {"token": token}
    with connect(_url(server, run_id, **params)) as ws:
        code, reason = _refusal(ws)
    assert code == 4401 and "token" in reason


@pytest.mark.parametrize("rate", ["0", "-1", "51", "fast", "nan"])
def test_bad_rate_refused(server: Server, rate: str) -> None:
    with connect(_url(server, 1, rate_hz=rate, token=TOKEN)) as ws:
        code, reason = _refusal(ws)
    assert code == 4422 and "rate_hz" in reason


def test_unknown_run_refused(server: Server) -> None:
    with connect(_url(server, 999_999, token=TOKEN)) as ws:
        code, reason = _refusal(ws)
    assert code == 4404 and "999999" in reason


def test_the_token_never_reaches_the_log(server: Server) -> None:
    """Browsers put the token in the stream's URL: the server logs the URL without it."""
    with connect(_url(server, 999_999, token=TOKEN)) as ws:
        _refusal(ws)
    # an HTTP request with the token in its query (the viewer's address) is logged the same way
    assert httpx.get(f"{server.url}/viewer/?run=1&token={TOKEN}").status_code < 500
    assert httpx.get(f"{server.url}/viewer/?token=").status_code == 401
    deadline = time.monotonic() + 5
    while "GET /viewer/?token=" not in server.log.read_text() and time.monotonic() < deadline:
        time.sleep(0.1)
    log = server.log.read_text()
    assert "/stream?token=***" in log or "&token=***" in log, log[-2000:]
    assert '"GET /viewer/?run=1&token=*** HTTP/1.1"' in log, log[-2000:]
    assert TOKEN not in log and "Logging error" not in log, log[-3000:]
