"""JSON request bodies nested deeper than documents ever are: refused with a 422 naming the field.

Every body that FastAPI would parse as JSON is measured before anything parses it: a document
a few hundred levels deep would otherwise run the JSON parser, the validators and the error
rendering into Python's recursion limit. The depth is counted at C speed (brackets outside
strings summed with numpy); the field path is worked out only for a body that is refused.
"""

from __future__ import annotations

import json
import re
from typing import Any

import numpy as np
from starlette.exceptions import HTTPException as StarletteHTTPException
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from sim_core.errors import MAX_NESTING, NESTED_TOO_DEEPLY, field_path

from . import problems

# a string to its closing quote, or to the end of an unterminated one, so every byte is read
# once (no retry from each quote inside a string that never closes)
_STRING = re.compile(rb'"(?:[^"\\]++|\\.?)*+(?:"|\Z)', re.DOTALL)
_TOKEN = re.compile(rb'[\[\]{},"]')
_OPEN, _CLOSE = frozenset(b"[{"), frozenset(b"]}")
_QUOTE = ord('"')
_STEP = np.zeros(256, dtype=np.int32)
_STEP[list(_OPEN)], _STEP[list(_CLOSE)] = 1, -1


def json_too_deep(body: bytes) -> str | None:
    """The field path of the first object or list nested more than ``MAX_NESTING`` levels deep
    in a JSON text, ``(body)`` for the text itself, or None when it is not that deep."""
    if body.count(b"[") + body.count(b"{") <= MAX_NESTING:
        return None
    if b"\\" in body:  # escaped quotes: strings found by pattern
        body_bytes = np.frombuffer(_STRING.sub(b'""', body), dtype=np.uint8)
        step = _STEP[body_bytes]
    else:  # quotes alternate opening and closing: strings found by counting them
        body_bytes = np.frombuffer(body, dtype=np.uint8)
        step = _STEP[body_bytes]
        step[(np.cumsum(body_bytes == _QUOTE, dtype=np.int32) & 1).astype(bool)] = 0
    depth = np.cumsum(step, dtype=np.int32)
    if depth.size == 0 or depth.max() <= MAX_NESTING:
        return None
    return _path_of_deep(body)


def _path_of_deep(body: bytes) -> str:
    """The path to where the nesting goes past the limit, reading keys and list indices."""
    loc: list[Any] = []  # per open container: its current key (object) or index (list)
    kinds: list[int] = []
    key_next = False
    pos = 0
    while m := _TOKEN.search(body, pos):
        c, pos = body[m.start()], m.end()
        if c == ord('"'):
            s = _STRING.match(body, m.start())
            assert s is not None  # the pattern matches any quote to the end at the latest
            pos = s.end()
            if key_next:
                try:
                    loc[-1] = json.loads(s.group())
                except ValueError:
                    loc[-1] = s.group()[1:-1].decode("utf-8", "replace")
                key_next = False
        elif c in _OPEN:
            if len(loc) == MAX_NESTING:
                return field_path(tuple(loc), frozenset(), "(body)")
            kinds.append(c)
            loc.append(0 if c == ord("[") else "")
            key_next = c == ord("{")
        elif c in _CLOSE:
            if loc:
                loc.pop()
                kinds.pop()
            key_next = False
        elif kinds and kinds[-1] == ord("["):  # a comma in a list: the next item
            loc[-1] += 1
        else:  # a comma in an object: a key follows
            key_next = bool(kinds)
    # the brackets summed past the limit only with ones this reading ignores (unbalanced)
    return "(body)"


def _is_json(scope: Scope) -> bool:
    """Whether FastAPI would parse this request's body as JSON: declared so, or untyped."""
    if scope.get("method") not in ("POST", "PUT", "PATCH"):
        return False
    headers = dict(scope.get("headers") or [])
    value = headers.get(b"content-type")
    if value is None:
        return True
    kind = value.split(b";")[0].strip().lower()
    return kind == b"application/json" or (
        kind.startswith(b"application/") and kind.endswith(b"+json")
    )


class NestingLimit:
    """Answers 422 to a JSON body nested more than ``MAX_NESTING`` levels deep, before the app
    reads it; sits inside the body limit, so the body it holds is bounded."""

    def __init__(self, app: ASGIApp) -> None:
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http" or not _is_json(scope):
            await self.app(scope, receive, send)
            return
        chunks: list[bytes] = []
        last: Message | None = None
        refused: StarletteHTTPException | None = None
        try:
            while True:
                last = await receive()
                if last["type"] != "http.request":
                    break
                chunks.append(last.get("body", b""))
                if not last.get("more_body", False):
                    break
        except StarletteHTTPException as e:  # over the body limit: the app answers it
            refused = e
        body = b"".join(chunks)
        complete = refused is None and last is not None and last["type"] == "http.request"
        if complete:
            field = json_too_deep(body)
            if field is not None:
                response = problems.problem_response(
                    scope.get("path", ""), 422, f"{field}: {NESTED_TOO_DEEPLY}",
                    type_=problems.INVALID, title="Invalid request",
                    issues=[problems.issue(field, None, NESTED_TOO_DEEPLY)],
                )  # fmt: skip
                await response(scope, receive, send)
                return
        # the app reads the same body; one cut short goes on to its refusal or disconnect
        replay: list[Message] = [{"type": "http.request", "body": body, "more_body": not complete}]
        if last is not None and last["type"] != "http.request":
            replay.append(last)

        async def replayed() -> Message:
            if replay:
                return replay.pop(0)
            if refused is not None:
                raise refused
            return await receive()

        await self.app(scope, replayed, send)
