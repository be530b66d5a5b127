"""One vehicle's UDP socket and the ground stations talking to it (its peers).

Each datagram is framed and decoded on its own, with a parser per peer: a truncated datagram
costs only itself, never the next good one (a stock pymavlink ``udpin`` shares one stream
parser between every sender). Sequence numbers, signing and rate limits are per peer too.
Only the gateway's loop thread calls into an endpoint.
"""

from __future__ import annotations

import logging
import socket
import time
from collections import Counter
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from typing import Any

from .dialect import mavlink as m
from .signing import SignatureCheck, sign_outgoing

log = logging.getLogger("glidestation.mavlink")

Address = tuple[str, int]
RECEIVE_BUFFER = 4 * 1024 * 1024
PEER_TIMEOUT_S = 30.0  # a ground station silent this long is forgotten
MAX_PEERS = 16
RATE_PER_S = 400.0  # datagrams a peer may send per second, on average ...
BURST = 800.0  # ... and at once
LOG_EVERY_S = 10.0  # bad input is logged at most this often per endpoint


def frames(datagram: bytes) -> Iterator[bytes | str]:
    """The MAVLink packets in one datagram, or the reason a stretch of it is not one."""
    i, n = 0, len(datagram)
    while i < n:
        stx = datagram[i]
        if stx == m.PROTOCOL_MARKER_V2:
            if i + 3 > n:
                yield "truncated header"
                return
            size = 12 + datagram[i + 1] + (13 if datagram[i + 2] & m.MAVLINK_IFLAG_SIGNED else 0)
        elif stx == m.PROTOCOL_MARKER_V1:
            if i + 2 > n:
                yield "truncated header"
                return
            size = 8 + datagram[i + 1]
        else:
            j = i + 1
            while j < n and datagram[j] not in (m.PROTOCOL_MARKER_V1, m.PROTOCOL_MARKER_V2):
                j += 1
            yield "not MAVLink"
            i = j
            continue
        if i + size > n:
            yield "truncated packet"
            return
        yield datagram[i : i + size]
        i += size


@dataclass
class Peer:
    """A ground station on one endpoint, known by its address."""

    address: Address
    parser: m.MAVLink
    packer: m.MAVLink
    signature: SignatureCheck | None
    seen: float = field(default_factory=time.monotonic)
    tokens: float = BURST
    system: int = 0  # the ground station's own system and component ids
    component: int = 0
    streams: dict[int, float] = field(default_factory=dict)  # message id -> interval s
    due: dict[int, float] = field(default_factory=dict)  # message id -> next send time
    state: dict[str, Any] = field(default_factory=dict)  # per-peer protocol state by module

    def allow(self, now: float) -> bool:
        self.tokens = min(BURST, self.tokens + (now - self.seen) * RATE_PER_S)
        self.seen = now
        if self.tokens < 1.0:
            return False
        self.tokens -= 1.0
        return True


Handler = Callable[["Endpoint", Peer, Any], None]
Hook = Callable[[bytes], None]


class Endpoint:
    """A bound UDP socket speaking for one MAVLink system."""

    def __init__(
        self, host: str, port: int, system_id: int, key: bytes | None, handler: Handler,
        on_new_peer: Callable[[Peer], None],
    ) -> None:  # fmt: skip
        self.system_id = system_id
        self.key = key
        self.handler = handler
        self.on_new_peer = on_new_peer
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        try:
            self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, RECEIVE_BUFFER)
            self.sock.bind((host, port))
        except OSError:
            self.sock.close()
            raise
        self.sock.setblocking(False)
        self.port = self.sock.getsockname()[1]
        self.peers: dict[Address, Peer] = {}
        self.errors: Counter[str] = Counter()
        self.received = 0
        self.sent = 0
        self.hooks: list[Hook] = []  # see every packet in and out (the tlog)
        self._probe = m.MAVLink(None)  # decodes a stranger's first packets
        self._logged = 0.0

    def close(self) -> None:
        self.sock.close()

    # receiving -----------------------------------------------------------------------------
    def _bad(self, reason: str, address: Address) -> None:
        self.errors[reason] += 1
        now = time.monotonic()
        if now - self._logged >= LOG_EVERY_S:
            self._logged = now
            log.warning(
                "MAVLink system %d: %s from %s:%d (counts so far: %s)", self.system_id, reason,
                *address, dict(self.errors),
            )  # fmt: skip

    def _peer(self, address: Address, now: float, signature: SignatureCheck | None) -> Peer | None:
        """A new ground station, once a packet from it has been decoded (None: too many)."""
        if len(self.peers) >= MAX_PEERS:
            self.expire(now)
            if len(self.peers) >= MAX_PEERS:
                return None
        packer = m.MAVLink(None, srcSystem=self.system_id, srcComponent=1)
        if self.key is not None:
            sign_outgoing(packer, self.key)
        peer = Peer(address, m.MAVLink(None), packer, signature)
        self.peers[address] = peer
        self.on_new_peer(peer)
        return peer

    def receive(self, budget: int = 256) -> None:
        """Read and handle up to ``budget`` datagrams that are waiting."""
        for _ in range(budget):
            try:
                datagram, address = self.sock.recvfrom(65535)
            except (BlockingIOError, InterruptedError):
                return
            except OSError as e:  # e.g. ICMP port unreachable from a peer that went away
                self.errors[f"socket: {e.strerror}"] += 1
                continue
            self._datagram(datagram, address)

    def _datagram(self, datagram: bytes, address: Address) -> None:
        now = time.monotonic()
        peer = self.peers.get(address)
        if peer is not None and not peer.allow(now):
            self.errors["rate limited"] += 1
            return
        # a stranger becomes a peer (and gets telemetry) only with a packet that decodes
        signature = peer.signature if peer else (
            SignatureCheck(self.key) if self.key is not None else None
        )  # fmt: skip
        for frame in frames(datagram):
            if isinstance(frame, str):
                self._bad(frame, address)
                continue
            if signature is not None:
                refused = signature.check(frame)
                if refused:
                    self._bad(f"{refused} packet", address)
                    continue
            try:
                msg = (peer.parser if peer else self._probe).decode(bytearray(frame))
            except m.MAVError as e:
                self._bad(str(e).split(" in msgID")[0].split(".")[0], address)
                continue
            if isinstance(msg, m.MAVLink_unknown):
                self.errors["unknown message"] += 1
                continue
            if peer is None:
                peer = self._peer(address, now, signature)
                if peer is None:
                    self._bad("too many peers", address)
                    return
            self.received += 1
            peer.seen = now
            peer.system, peer.component = msg.get_srcSystem(), msg.get_srcComponent()
            for hook in self.hooks:
                hook(frame)
            try:
                self.handler(self, peer, msg)
            except Exception:  # one bad message must not take the vehicle down
                log.exception("MAVLink system %d: handling %s", self.system_id, msg.get_type())

    def expire(self, now: float) -> None:
        for address, peer in list(self.peers.items()):
            if now - peer.seen > PEER_TIMEOUT_S:
                del self.peers[address]

    # sending -------------------------------------------------------------------------------
    def send(self, peer: Peer, msg: Any) -> None:
        buf = msg.pack(peer.packer)
        peer.packer.seq = (peer.packer.seq + 1) % 256
        try:
            self.sock.sendto(buf, peer.address)
        except OSError as e:  # a full buffer or an unreachable peer: that packet is lost
            self.errors[f"send: {e.strerror}"] += 1
            return
        self.sent += 1
        for hook in self.hooks:
            hook(buf)

    def broadcast(self, msg: Any) -> None:
        for peer in list(self.peers.values()):
            self.send(peer, msg)
