"""MAVLink 2 message signing, checked before anything about the packet is believed.

pymavlink's own check stores a stream's timestamp before it compares the signature, so one
forged packet with a timestamp far in the future blocks that stream for good. Here the
signature is checked first and the timestamp stored only for a packet that passed.
"""

from __future__ import annotations

import hashlib
import hmac
import struct
import time

from .dialect import mavlink as m

EPOCH_2015 = 1420070400  # signing timestamps count 10 µs units from 2015-01-01
NEW_STREAM_SLACK = 6_000_000  # a new stream may start up to one minute behind our clock
SIGNED = m.MAVLINK_IFLAG_SIGNED
# the only message a signed vehicle takes unsigned (a radio reports on the link itself)
UNSIGNED_ALLOWED = frozenset((m.MAVLINK_MSG_ID_RADIO_STATUS,))


def key_from_passphrase(passphrase: str) -> bytes:
    """The 32-byte secret key of a passphrase, as MAVProxy's ``signing setup`` makes it."""
    return hashlib.sha256(passphrase.encode("utf-8")).digest()


def now_timestamp() -> int:
    return int((time.time() - EPOCH_2015) * 100_000)


class SignatureCheck:
    """The signing state of one peer: the newest timestamp of each of its streams."""

    def __init__(self, key: bytes) -> None:
        self.key = key
        self.streams: dict[tuple[int, int, int], int] = {}

    def check(self, frame: bytes) -> str | None:
        """Why a MAVLink 2 frame is refused (None: accepted). ``frame`` is one whole packet."""
        if frame[0] != m.PROTOCOL_MARKER_V2 or not frame[2] & SIGNED:
            msg_id = frame[7] | frame[8] << 8 | frame[9] << 16 if frame[0] == 0xFD else frame[5]
            return None if msg_id in UNSIGNED_ALLOWED else "unsigned"
        if len(frame) < 10 + 2 + 13:
            return "truncated signature"
        digest = hashlib.sha256(self.key + frame[:-6]).digest()[:6]
        if not hmac.compare_digest(digest, frame[-6:]):
            return "bad signature"
        link_id = frame[-13]
        low, high = struct.unpack("<IH", frame[-12:-6])
        stamp = low | high << 32
        stream = (link_id, frame[5], frame[6])
        last = self.streams.get(stream)
        if last is not None and stamp <= last:
            return "replayed"
        if last is None and stamp + NEW_STREAM_SLACK < now_timestamp():
            return "stale timestamp"
        self.streams[stream] = stamp
        return None


def sign_outgoing(packer: m.MAVLink, key: bytes, link_id: int = 0) -> None:
    """Sign everything ``packer`` packs from now on."""
    packer.signing.secret_key = key
    packer.signing.link_id = link_id
    packer.signing.sign_outgoing = True
    packer.signing.timestamp = now_timestamp()
