"""The gateway under bad input and with signing, over real UDP against ``glidestation serve``:
garbage, truncated, corrupted and flooding datagrams from another peer during an upload;
each datagram parsed on its own; a signed vehicle refusing unsigned, forged and replayed
packets, and a forged future timestamp not blocking the link."""

from __future__ import annotations

import hashlib
import json
import socket
import time
from collections.abc import Iterator

import httpx
import pytest
from mavlink_gcs import SHORT_ROUTE, gcs, mavlink, open_vehicle
from server_harness import Server

SIGNED_SYSTEM = 7
PASSPHRASE = "correct horse battery staple"
KEY = hashlib.sha256(PASSPHRASE.encode()).digest()


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Server]:
    s = Server(tmp_path_factory.mktemp("gs") / "data")
    s.extra_env = {
        "GLIDESTATION_MAVLINK_BASE_PORT": "15800",
        "GLIDESTATION_MAVLINK_SIGNING": json.dumps({str(SIGNED_SYSTEM): PASSPHRASE}),
    }
    s.start()
    yield s
    s.kill()


class RawPeer:
    """A bare UDP socket and a packer of our choosing: sends exactly the bytes we make."""

    def __init__(self, port: int, system: int = 201, key: bytes | None = None) -> None:
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.settimeout(0.2)
        self.address = ("127.0.0.1", port)
        self.packer = mavlink.MAVLink(None, srcSystem=system, srcComponent=190)
        if key is not None:
            self.packer.signing.secret_key = key
            self.packer.signing.sign_outgoing = True
            self.packer.signing.link_id = 1
            self.packer.signing.timestamp = int((time.time() - 1420070400) * 100_000)
        self.parser = mavlink.MAVLink(None)
        if key is not None:
            self.parser.signing.secret_key = key

    def pack(self, msg: object) -> bytes:
        buf = msg.pack(self.packer)  # type: ignore[attr-defined]
        self.packer.seq = (self.packer.seq + 1) % 256
        return buf

    def send(self, data: bytes) -> None:
        self.sock.sendto(data, self.address)

    def messages(self, seconds: float) -> list:
        out, deadline = [], time.monotonic() + seconds
        while time.monotonic() < deadline:
            try:
                data = self.sock.recv(65535)
            except TimeoutError:
                continue
            out.extend(self.parser.parse_buffer(data) or [])
        return out

    def close(self) -> None:
        self.sock.close()


def _request_version(target: int) -> object:
    return mavlink.MAVLink_command_long_message(
        target, 1, mavlink.MAV_CMD_REQUEST_MESSAGE, 0, 148, 0, 0, 0, 0, 0, 0
    )


def _acks(messages: list) -> list:
    return [m for m in messages if m.get_type() == "COMMAND_ACK"]


def _vehicle(http: httpx.Client, system_id: int) -> dict:
    return next(v for v in http.get("/mavlink/vehicles").json()["items"]
                if v["system_id"] == system_id)  # fmt: skip


def test_each_datagram_is_parsed_on_its_own(http: httpx.Client) -> None:
    v = open_vehicle(http, SHORT_ROUTE)
    peer = RawPeer(v["port"])
    try:
        good = peer.pack(_request_version(v["system_id"]))
        peer.send(good[: len(good) // 2])  # truncated: must not swallow the next datagram
        peer.send(good)
        # two packets in one datagram: both answered
        peer.send(peer.pack(_request_version(v["system_id"])) +
                  peer.pack(_request_version(v["system_id"])))  # fmt: skip
        got = peer.messages(1.5)
        assert len(_acks(got)) == 3
        assert sum(m.get_type() == "AUTOPILOT_VERSION" for m in got) == 3
    finally:
        peer.close()
    errors = _vehicle(http, v["system_id"])["errors"]
    assert errors.get("truncated packet") == 1


def test_garbage_and_flood_during_an_upload(http: httpx.Client) -> None:
    v = open_vehicle(http, SHORT_ROUTE)
    attacker = RawPeer(v["port"], system=202)
    try:
        with gcs(v["port"], target=v["system_id"]) as g:
            items = g.download()
            g.mav.mission_count_send(g.target, 1, len(items), 0)
            good = attacker.pack(_request_version(v["system_id"]))
            bad_crc = bytearray(good)
            bad_crc[-1] ^= 0xFF
            unknown = bytearray(good)
            unknown[7:10] = (60000).to_bytes(3, "little")  # no such message id
            noise = [b"\x00" * 40, b"\xfd\x09", bytes(range(256)), bytes(bad_crc),
                     bytes(unknown), good[:11], b"\xfe\xff" + b"\x01" * 30]  # fmt: skip
            seq = 0
            t0 = time.monotonic()
            while seq < len(items):
                for junk in noise:
                    attacker.send(junk)
                for _ in range(300):  # a flood between every item
                    attacker.send(good)
                msg = g.wait(["MISSION_REQUEST_INT", "MISSION_ACK"], 5)
                assert msg.get_type() == "MISSION_REQUEST_INT", msg
                it = items[msg.seq]
                it.target_system, it.seq = g.target, msg.seq
                g.mav.send(it)
                seq = msg.seq + 1
            assert g.wait("MISSION_ACK", 10).type == mavlink.MAV_MISSION_ACCEPTED
            assert time.monotonic() - t0 < 20
            g.wait("HEARTBEAT", 3)  # still streaming to the well-behaved station
        listed = _vehicle(http, v["system_id"])
        assert listed["mission_revision"] == 2
        errors = listed["errors"]
        for reason in ("not MAVLink", "rate limited", "truncated packet"):
            assert errors.get(reason, 0) > 0, errors
        assert any("CRC" in k for k in errors), errors
        assert errors.get("unknown message", 0) > 0, errors
    finally:
        attacker.close()
    assert http.get("/health").status_code == 200


def test_signed_vehicle_refuses_unsigned_forged_and_replayed(http: httpx.Client) -> None:
    v = open_vehicle(http, SHORT_ROUTE, system_id=SIGNED_SYSTEM)
    assert v["signed"]
    signed = RawPeer(v["port"], system=203, key=KEY)
    unsigned = RawPeer(v["port"], system=204)
    forger = RawPeer(v["port"], system=203, key=b"\x01" * 32)
    try:
        # unsigned: no answer at all
        unsigned.send(unsigned.pack(_request_version(SIGNED_SYSTEM)))
        assert _acks(unsigned.messages(1.0)) == []
        # signed with the right key: answered, and the answers are signed
        packet = signed.pack(_request_version(SIGNED_SYSTEM))
        signed.send(packet)
        got = signed.messages(1.0)
        assert len(_acks(got)) == 1 and all(m._signed for m in got)
        # the same packet again is a replay
        signed.send(packet)
        assert _acks(signed.messages(1.0)) == []
        # a forged packet stamped far in the future must not block the real stream
        forger.packer.signing.timestamp = signed.packer.signing.timestamp + 10**12
        forger.packer.signing.link_id = 1
        forger.send(forger.pack(_request_version(SIGNED_SYSTEM)))
        signed.send(signed.pack(_request_version(SIGNED_SYSTEM)))
        assert len(_acks(signed.messages(1.0))) == 1
    finally:
        for p in (signed, unsigned, forger):
            p.close()
    errors = _vehicle(http, SIGNED_SYSTEM)["errors"]
    for reason in ("unsigned packet", "replayed packet", "bad signature packet"):
        assert errors.get(reason, 0) >= 1, errors
