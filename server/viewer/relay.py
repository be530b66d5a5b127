"""The browser's only way to the viewer: viser's client files and its WebSocket, relayed from
the public port under ``/viewer/``, both behind the API token.

``GET /viewer/?token=…&run=…&ensemble=…`` keeps the token (and the run and the ensemble to
show) in cookies scoped to
``/viewer`` and redirects to the same address without the token, so it stays out of the
address bar and the history. viser's page opens its socket at the page's own URL without the
query, so the cookie is what carries the token to ``/viewer`` (the socket). The cookies are
``HttpOnly`` (no script reads them) and ``SameSite=Lax``: browsers never send them with a
socket or a fetch from another site's page. A socket without a valid token is closed with
4401 and a reason.
"""

from __future__ import annotations

import asyncio
import contextlib
import hmac
from urllib.parse import urlencode

import httpx
import websockets
from fastapi import APIRouter, Request, Response
from fastapi.responses import RedirectResponse
from starlette.websockets import WebSocket, WebSocketDisconnect

from ..problems import NOT_FOUND, UNAUTHORIZED, ApiProblem
from ..stream import UNAUTHORIZED as CLOSE_UNAUTHORIZED

PREFIX = "/viewer"
TOKEN_COOKIE = "glidestation_token"
RUN_COOKIE = "glidestation_viewer_run"
ENSEMBLE_COOKIE = "glidestation_viewer_ensemble"
# what the page may ask the viewer to show first: query key → its cookie
SHOWN = {"run": RUN_COOKIE, "ensemble": ENSEMBLE_COOKIE}
CLOSE_VIEWER_OFF = 4404
# what viser's HTTP answers carry that the relay passes on
PASSED_HEADERS = ("content-type", "content-encoding", "content-length")

router = APIRouter(tags=["viewer"])


def _given_token(query: dict[str, str], cookies: dict[str, str]) -> str | None:
    return query.get("token") or cookies.get(TOKEN_COOKIE)


def _valid(token: str | None, expected: str) -> bool:
    return token is not None and hmac.compare_digest(token.encode(), expected.encode())


def _viewer_port(request: Request | WebSocket) -> int | None:
    viewer = getattr(request.app.state, "viewer", None)
    return None if viewer is None else viewer.port


@router.get(PREFIX, include_in_schema=False)
def viewer_root(request: Request) -> RedirectResponse:
    """``/viewer`` → ``/viewer/`` with the same query (viser's page wants the slash)."""
    query = f"?{request.url.query}" if request.url.query else ""
    return RedirectResponse(f"{PREFIX}/{query}", status_code=307)


@router.get(PREFIX + "/{path:path}", include_in_schema=False)
async def viewer_file(request: Request, path: str) -> Response:
    """viser's client files, fetched from the loopback viser server."""
    expected: str = request.app.state.token.value
    query = dict(request.query_params)
    if not _valid(_given_token(query, dict(request.cookies)), expected):
        raise ApiProblem(
            401, "the viewer needs the API token: open /viewer/?token=<token>",
            type_=UNAUTHORIZED,
        )  # fmt: skip
    port = _viewer_port(request)
    if port is None:
        raise ApiProblem(404, "the 3D viewer is off (GLIDESTATION_VIEWER=false)", type_=NOT_FOUND)
    if "token" in query:  # into a cookie, and out of the address bar and the history
        rest = urlencode({k: v for k, v in query.items() if k != "token"})
        out: Response = RedirectResponse(f"{request.url.path}?{rest}" if rest else request.url.path,
                                         status_code=303)  # fmt: skip
        _remember(out, request, TOKEN_COOKIE, query["token"])
        for key, cookie in SHOWN.items():  # what this opening asks for, not a past one's
            if query.get(key, "").isdigit():
                _remember(out, request, cookie, query[key])
            else:
                out.delete_cookie(cookie, path=PREFIX)
        return out
    headers = {"Accept-Encoding": request.headers.get("accept-encoding", "identity")}
    url = f"http://127.0.0.1:{port}/{path}"
    async with (
        httpx.AsyncClient(timeout=10) as client,
        client.stream("GET", url, headers=headers) as upstream,
    ):
        body = b"".join([chunk async for chunk in upstream.aiter_raw()])  # still compressed
    if upstream.status_code == 404:
        raise ApiProblem(404, f"the viewer has no file {path!r}", type_=NOT_FOUND)
    out = Response(
        body, status_code=upstream.status_code,
        headers={k: v for k, v in upstream.headers.items() if k.lower() in PASSED_HEADERS},
    )  # fmt: skip
    out.headers["Cache-Control"] = "no-store"
    for key, cookie in SHOWN.items():
        if query.get(key, "").isdigit():
            _remember(out, request, cookie, query[key])
    return out


def _remember(response: Response, request: Request, name: str, value: str) -> None:
    """A cookie for the viewer's own requests only: not for scripts, not sent from another
    site's pages (Lax still sends it when a link from elsewhere opens the viewer)."""
    response.set_cookie(name, value, path=PREFIX, httponly=True, samesite="lax",
                        secure=request.url.scheme == "https")  # fmt: skip


@router.websocket(PREFIX)
@router.websocket(PREFIX + "/")
async def viewer_socket(ws: WebSocket) -> None:
    """viser's WebSocket, relayed both ways once the token checks out."""
    offered = ws.scope.get("subprotocols") or []
    protocol = next((p for p in offered if p.startswith("viser-v")), None)
    await ws.accept(subprotocol=protocol)  # first, so the close code reaches the browser
    expected: str = ws.app.state.token.value
    if not _valid(_given_token(dict(ws.query_params), dict(ws.cookies)), expected):
        await ws.close(CLOSE_UNAUTHORIZED, "the viewer needs the API token: ?token= or cookie")
        return
    port = _viewer_port(ws)
    if port is None:
        await ws.close(CLOSE_VIEWER_OFF, "the 3D viewer is off")
        return
    shown = {key: ws.query_params.get(key) or ws.cookies.get(cookie, "")
             for key, cookie in SHOWN.items()}  # fmt: skip
    query = urlencode({k: v for k, v in shown.items() if v.isdigit()})
    url = f"ws://127.0.0.1:{port}/?{query}"
    try:
        async with websockets.connect(
            url, subprotocols=[protocol] if protocol else None, max_size=None,
            compression=None, open_timeout=10,
        ) as upstream:  # fmt: skip
            await _pump(ws, upstream)
    except (OSError, websockets.WebSocketException):
        with contextlib.suppress(RuntimeError):
            await ws.close(1011, "the viewer is not answering")


async def _pump(ws: WebSocket, upstream: websockets.ClientConnection) -> None:
    """Copy messages both ways until either side closes."""

    async def down() -> None:
        async for message in upstream:
            if isinstance(message, bytes):
                await ws.send_bytes(message)
            else:
                await ws.send_text(message)

    async def up() -> None:
        while True:
            message = await ws.receive()
            if message["type"] == "websocket.disconnect":
                return
            if message.get("bytes") is not None:
                await upstream.send(message["bytes"])
            elif message.get("text") is not None:
                await upstream.send(message["text"])

    tasks = [asyncio.ensure_future(down()), asyncio.ensure_future(up())]
    try:
        await asyncio.wait(tasks, return_when=asyncio.FIRST_COMPLETED)
    except (WebSocketDisconnect, websockets.ConnectionClosed):
        pass
    finally:
        for t in tasks:
            t.cancel()
        for t in tasks:
            with contextlib.suppress(asyncio.CancelledError, Exception):
                await t
    with contextlib.suppress(RuntimeError, WebSocketDisconnect):  # the browser may be gone
        await ws.close(1000)
