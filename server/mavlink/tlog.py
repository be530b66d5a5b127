"""Telemetry logs: every MAVLink packet a vehicle sends and receives during a run, as a
``.tlog`` (each packet after its 8-byte big-endian time in microseconds since 1970), the
format MAVProxy, QGroundControl and pymavlink's tools read."""

from __future__ import annotations

import struct
import time
from pathlib import Path
from typing import IO


def tlog_path(data_dir: Path, run_id: int) -> Path:
    return data_dir / "runs" / f"{run_id}" / "mavlink.tlog"


class Tlog:
    """An open log; ``write`` is the endpoint hook (called on the gateway's loop only)."""

    def __init__(self, path: Path) -> None:
        path.parent.mkdir(parents=True, exist_ok=True)
        self.path = path
        self._file: IO[bytes] | None = path.open("ab", buffering=64 * 1024)

    def write(self, packet: bytes) -> None:
        if self._file is not None:
            self._file.write(struct.pack(">Q", int(time.time() * 1e6)) + packet)

    def flush(self) -> None:
        if self._file is not None:
            self._file.flush()

    def close(self) -> None:
        if self._file is not None:
            self._file.close()
            self._file = None
