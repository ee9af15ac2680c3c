"""UDP endpoints: the SITL HAL's serial ports for MAVLink.

* :class:`UdpOut` (``--out udp:HOST:PORT``) sends to a listening client from its
  own socket and takes whatever comes back to that socket (clients that
  ``udpin`` reply to the address they heard from).
* :class:`UdpIn` (``--in udp:HOST:PORT``) binds the port and answers every peer
  that has sent to it (clients that ``udpout``).

A client that is not listening yet, has gone or comes back (ICMP port
unreachable, ECONNREFUSED) never disturbs the vehicle: send and receive errors
are counted and ignored, and an ``--out`` whose client's port refuses stops that
flush there (ArduPilot SITL's udpclient, a connected socket too, keeps what a
refused send did not take), so a missing client costs the loop one datagram a
flush, not the whole telemetry.  Whole datagrams are handed over; the firmware's
decoder splits them into frames.  What the vehicle sends goes out as ArduPilot SITL
sends it: the frames written since the last flush, whole, up to
:data:`DATAGRAM_BYTES` a datagram.

Exposure and bounds: an ``--out`` socket is bound to the loopback interface when its destination is on
loopback and takes datagrams only from that destination; an ``--in`` socket answers at most
:data:`MAX_PEERS` peers (a new one is refused while the table is full, never at the expense of one that
is talking); a TCP server takes at most :data:`MAX_TCP_CLIENTS` connections (more are closed at once, with
a log line).  No socket is read while its link has a backlog, so a flood waits in the kernel's buffers
(and overflows them there), never in the emulator's memory.
"""

from __future__ import annotations

import errno
import ipaddress
import logging
import selectors
import socket
import time

from autopilot.hal import Link
from autopilot.ratelimit import TokenBucket

log = logging.getLogger("xquad.network")

MAX_DATAGRAM = 65535
#: what one datagram carries at most [bytes]: the frames written since the last flush, whole, as ArduPilot
#: SITL's UDP ports send them (UARTDriver::_timer_tick: up to 10000 bytes of whole MAVLink packets a datagram)
DATAGRAM_BYTES = 10000
BULK_RATE = 2000.0         # bulk messages (parameter lists) per wall second a link accepts
BULK_BURST = 64
PEER_TIMEOUT_S = 60.0
MAX_PEERS = 16
RX_BACKLOG = 32            # deliveries a link may hold unread before its socket is left alone
# What one endpoint (or TCP client) takes per second -- of wall time or of simulated time, whichever has gone
# by faster -- with a burst for a parameter load or a 700-item mission: paced, a flood costs the loop at most
# this much of the wall clock; unpaced (--speedup max) at most this much per simulated second, as ArduPilot
# SITL reads a bounded amount each loop (a flood then slows the vehicle's clock, never stops it), so a ground
# station's streams are taken whole at any speed.  The rest waits (TCP) or overflows (UDP) in the kernel's
# buffers.
RX_DATAGRAMS_PER_S, RX_DATAGRAM_BURST = 1000.0, 1500
RX_BYTES_PER_S, RX_BYTE_BURST = 100_000.0, 64_000
MAX_TCP_CLIENTS = 8
TCP_READ = 4096            # bytes read from one TCP client per poll
LISTEN_BACKLOG = 64


class InputBudget:
    """A token bucket whose clock is the wall's or the simulation's, whichever has moved on further since the
    last call (the simulated time: the endpoint's caller's; None: the wall's alone)."""

    def __init__(self, rate: float, burst: float) -> None:
        self._wall_us = _wall_us()
        self._sim_us: int | None = None
        self._clock_us = 0
        self.bucket = TokenBucket(rate, burst, 0)

    def _now(self, sim_us: int | None) -> int:
        wall = _wall_us()
        step = wall - self._wall_us
        if sim_us is not None:
            if self._sim_us is not None and sim_us - self._sim_us > step:
                step = sim_us - self._sim_us
            self._sim_us = sim_us
        self._wall_us = wall
        if step > 0:
            self._clock_us += step
        return self._clock_us

    def take(self, sim_us: int | None, n: float = 1.0) -> bool:
        return self.bucket.take(self._now(sim_us), n)

    def refund(self, n: float) -> None:
        self.bucket.refund(n)


def _wall_us() -> int:
    return int(time.monotonic() * 1e6)


def _decade(n: int) -> bool:
    """True for 1, 10, 100, 1000...: how often a repeated refusal is logged."""
    while n >= 10 and n % 10 == 0:
        n //= 10
    return n == 1


class EndpointError(ValueError):
    """An endpoint string is malformed or its address cannot be used."""


def parse_endpoint(text: str, option: str, scheme: str = "udp", listening: bool = False) -> tuple[str, int]:
    """``udp:HOST:PORT`` (or ``HOST:PORT``) -> (host, port); ``scheme`` names the one the option takes.
    ``listening``: an address we bind, where port 0 asks the OS for a free one (printed once bound)."""
    prefix = scheme + ":"
    spec = text[len(prefix):] if text.startswith(prefix) else text
    host, sep, port = spec.rpartition(":")
    if not sep or not host:
        raise EndpointError(f"{option} {text!r}: expected {scheme}:HOST:PORT")
    try:
        port_n = int(port)
    except ValueError:
        raise EndpointError(f"{option} {text!r}: port {port!r} is not a number") from None
    if not (0 if listening else 1) <= port_n < 65536:
        raise EndpointError(f"{option} {text!r}: port must be {0 if listening else 1}..65535")
    return host, port_n


class Readiness:
    """Which sockets have something to read, asked of the OS once a loop tick (one ``selectors`` call for all
    of them): a quiet socket then costs no ``recvfrom``/``accept`` raising BlockingIOError every 2.5 ms."""

    def __init__(self) -> None:
        self._selector = selectors.DefaultSelector()
        self.ready: set = set()

    def add(self, sock) -> None:
        self._selector.register(sock, selectors.EVENT_READ)

    def remove(self, sock) -> None:
        """Before ``sock`` is closed."""
        try:
            self._selector.unregister(sock)
        except (KeyError, ValueError):
            pass

    def refresh(self) -> None:
        self.ready = {key.fileobj for key, _ in self._selector.select(0)}

    def close(self) -> None:
        self._selector.close()


class _Endpoint:
    kind = "?"
    readiness: Readiness | None = None     # set: read only when the OS says there is something

    def __init__(self, host: str, port: int):
        self.host, self.port = host, port
        self.link = Link(f"{self.kind}:{host}:{port}")
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.setblocking(False)
        self.errors = 0
        self.refused = 0               # datagrams from sources this endpoint does not answer
        self.dropped = 0               # datagrams read past the input budget (a flood) and dropped
        self._rx_budget = InputBudget(RX_DATAGRAMS_PER_S, RX_DATAGRAM_BURST)
        self._bulk_tokens = float(BULK_BURST)
        self._bulk_time = time.monotonic()
        self.link.grant_bulk(BULK_BURST)

    def describe(self) -> str:
        return f"{self.kind} udp:{self.host}:{self.port}"

    def watch(self, readiness: Readiness) -> None:
        self.readiness = readiness
        readiness.add(self.sock)

    def _recv_all(self, sim_us: int | None):
        while self.link.pending() < RX_BACKLOG:
            try:
                data, addr = self.sock.recvfrom(MAX_DATAGRAM)
            except BlockingIOError:
                return
            except OSError as exc:        # ECONNREFUSED and friends: the peer is not there (yet)
                if exc.errno in (errno.EAGAIN, errno.EWOULDBLOCK):
                    return
                self.errors += 1
                continue
            if not self._rx_budget.take(sim_us):
                self.dropped += 1
                return
            yield data, addr

    def poll(self, sim_us: int | None = None) -> None:
        """Take what arrived, within the input budget (``sim_us``: the simulated time now, for its clock)."""
        now = time.monotonic()
        self._bulk_tokens = min(BULK_BURST, self._bulk_tokens + (now - self._bulk_time) * BULK_RATE)
        self._bulk_time = now
        self.link.grant_bulk(int(self._bulk_tokens))
        if self.readiness is not None and self.sock not in self.readiness.ready:
            return
        for data, addr in self._recv_all(sim_us):
            if self._heard(addr, now):
                self.link.deliver(data)
            else:
                self.refused += 1

    def _outgoing(self) -> list[bytes]:
        """What the link wrote since the last flush, as datagrams of whole frames (the bulk budget brought down
        to what it used)."""
        out = self.link.drain_datagrams(DATAGRAM_BYTES)
        room = self.link.bulk_room()
        if room is not None:
            self._bulk_tokens = max(0.0, min(self._bulk_tokens, float(room)))
        return out

    def flush(self) -> None:
        out = self._outgoing()
        if not out:
            return
        for addr in self._destinations():
            for data in out:
                try:
                    self.sock.sendto(data, addr)
                except OSError:
                    self.errors += 1

    def _heard(self, addr, now: float) -> bool:
        """True when a datagram from ``addr`` is taken."""
        return True

    def _destinations(self):
        return ()

    def close(self) -> None:
        if self.readiness is not None:
            self.readiness.remove(self.sock)
        self.sock.close()


class UdpOut(_Endpoint):
    kind = "out"

    def __init__(self, host: str, port: int):
        super().__init__(host, port)
        self.unheard = 0               # flushes cut short: the client's port refused (nobody listening)
        try:
            self.addr = socket.getaddrinfo(host, port, socket.AF_INET, socket.SOCK_DGRAM)[0][4]
            # on loopback the socket is reachable from this machine only; elsewhere from the route's interface
            self.sock.bind(("127.0.0.1" if ipaddress.ip_address(self.addr[0]).is_loopback else "0.0.0.0", 0))
            # connected, as ArduPilot SITL's udpclient: the kernel takes datagrams from the client alone, and a
            # send says when nobody listens there
            self.sock.connect(self.addr)
        except OSError as exc:
            self.sock.close()
            raise EndpointError(f"--out udp:{host}:{port}: {exc.strerror or exc}") from None

    def flush(self) -> None:
        """The datagrams to the client on the connected socket; when nobody listens there (the port unreachable:
        the send refused), the rest of them are not sent -- as ArduPilot SITL's udpclient, whose send fails and
        whose telemetry then waits -- and the next flush tries again."""
        out = self._outgoing()
        send = self.sock.send
        for data in out:
            try:
                send(data)
            except ConnectionRefusedError:
                self.unheard += 1
                return
            except OSError:
                self.errors += 1


class UdpIn(_Endpoint):
    kind = "in"

    def __init__(self, host: str, port: int):
        super().__init__(host, port)
        self.peers: dict[tuple, float] = {}
        try:
            self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
            self.sock.bind((host, port))
        except OSError as exc:
            self.sock.close()
            hint = " (something else is listening there)" if exc.errno == errno.EADDRINUSE else ""
            raise EndpointError(f"--in udp:{host}:{port}: {exc.strerror or exc}{hint}") from None
        self.port = self.sock.getsockname()[1]          # (port 0: the one the OS chose)

    def _heard(self, addr, now: float) -> bool:
        if addr not in self.peers:
            self._expire(now)
            if len(self.peers) >= MAX_PEERS:       # full: the newcomer waits for a silent peer to expire
                if _decade(self.refused + 1):
                    log.warning("--in udp:%s:%d: %d peers already; datagrams from %s:%d refused (a peer "
                                "silent for %.0f s frees its place; %d refused so far)", self.host, self.port,
                                MAX_PEERS, addr[0], addr[1], PEER_TIMEOUT_S, self.refused + 1)
                return False
        self.peers[addr] = now
        return True

    def _expire(self, now: float) -> None:
        for addr in [a for a, t in self.peers.items() if now - t > PEER_TIMEOUT_S]:
            del self.peers[addr]

    def _destinations(self):
        self._expire(time.monotonic())
        return tuple(self.peers)


class TcpClient:
    """One accepted TCP connection: a byte-stream link of its own (its own MAVLink channel)."""

    def __init__(self, sock: socket.socket, addr, readiness: Readiness | None = None):
        self.sock = sock
        self.addr = addr
        self.readiness = readiness
        if readiness is not None:
            readiness.add(sock)
        self.sock.setblocking(False)
        self.sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        self.link = Link(f"tcp:{addr[0]}:{addr[1]}", datagram=False)
        self.link.grant_bulk(BULK_BURST)
        self._pending = b""
        self.closed = False
        self._rx_budget = InputBudget(RX_BYTES_PER_S, RX_BYTE_BURST)

    def poll(self, tokens: int, sim_us: int | None = None) -> None:
        self.link.grant_bulk(tokens)
        if self.readiness is not None and self.sock not in self.readiness.ready:
            return
        while not self.closed and self.link.pending() < RX_BACKLOG and self._rx_budget.take(sim_us, TCP_READ):
            try:
                data = self.sock.recv(TCP_READ)
            except BlockingIOError:
                self._rx_budget.refund(TCP_READ)            # nothing there: nothing spent
                return
            except OSError:
                self.close()
                return
            if not data:
                self.close()
                return
            self._rx_budget.refund(TCP_READ - len(data))
            self.link.deliver(data)

    def flush(self) -> None:
        out = self.link.drain()
        if self.closed:
            return
        self._pending += b"".join(out)
        while self._pending:
            try:
                sent = self.sock.send(self._pending)
            except BlockingIOError:
                break
            except OSError:
                self.close()
                return
            self._pending = self._pending[sent:]
        if len(self._pending) > 4 * 1024 * 1024:
            # a client that stopped reading: drop everything unsent (it resynchronises on the next frame)
            self._pending = b""

    def close(self) -> None:
        if not self.closed:
            self.closed = True
            if self.readiness is not None:
                self.readiness.remove(self.sock)
            try:
                self.sock.close()
            except OSError:
                pass


class TcpServer:
    """``--serve tcp:HOST:PORT``: accepts any number of clients, each its own channel (like ArduPilot's 5760)."""

    kind = "serve"

    def __init__(self, host: str, port: int):
        self.host, self.port = host, port
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            self.sock.bind((host, port))
            self.sock.listen(LISTEN_BACKLOG)
        except OSError as exc:
            self.sock.close()
            hint = ""
            if exc.errno == errno.EADDRINUSE:
                hint = " (another emulator or SITL is running there: stop it, or start this one with --instance N)"
            raise EndpointError(f"--serve tcp:{host}:{port}: {exc.strerror or exc}{hint}") from None
        self.port = self.sock.getsockname()[1]          # (port 0: the one the OS chose)
        self.sock.setblocking(False)
        self.clients: list[TcpClient] = []
        self.refused = 0
        self.signing_exempt = False            # its clients' links take unsigned messages
        self._bulk_tokens = float(BULK_BURST)
        self._bulk_time = time.monotonic()
        self.readiness: Readiness | None = None

    def watch(self, readiness: Readiness) -> None:
        self.readiness = readiness
        readiness.add(self.sock)

    def describe(self) -> str:
        return f"serve tcp:{self.host}:{self.port}"

    def accept(self) -> list[TcpClient]:
        """New connections since the last call."""
        new: list[TcpClient] = []
        if self.readiness is not None and self.sock not in self.readiness.ready:
            return new
        while True:
            try:
                sock, addr = self.sock.accept()
            except (BlockingIOError, InterruptedError):
                break
            except OSError:
                break
            if len(self.clients) >= MAX_TCP_CLIENTS:
                self.refused += 1
                if _decade(self.refused):                 # 1st, 10th, 100th...: a flood of connects is no log flood
                    log.warning("TCP client %s:%d refused: %d clients already connected to port %d (the limit; "
                                "%d refused so far)", addr[0], addr[1], MAX_TCP_CLIENTS, self.port, self.refused)
                sock.close()
                continue
            client = TcpClient(sock, addr, self.readiness)
            client.link.signing_exempt = self.signing_exempt
            self.clients.append(client)
            new.append(client)
        return new

    def poll(self, sim_us: int | None = None) -> None:
        now = time.monotonic()
        self._bulk_tokens = min(BULK_BURST, self._bulk_tokens + (now - self._bulk_time) * BULK_RATE)
        self._bulk_time = now
        for c in self.clients:
            c.poll(int(self._bulk_tokens), sim_us)

    def flush(self) -> None:
        for c in self.clients:
            c.flush()
            self._bulk_tokens = max(0.0, self._bulk_tokens - c.link.bulk_taken())

    def reap(self) -> list[TcpClient]:
        """Connections that have closed (removed from the server)."""
        gone = [c for c in self.clients if c.closed]
        self.clients = [c for c in self.clients if not c.closed]
        return gone

    def links(self) -> list[Link]:
        return [c.link for c in self.clients]

    def close(self) -> None:
        for c in self.clients:
            c.close()
        if self.readiness is not None:
            self.readiness.remove(self.sock)
        self.sock.close()


def parse_tcp_endpoint(text: str, option: str) -> tuple[str, int]:
    if not text.startswith("tcp:"):
        raise EndpointError(f"{option} {text!r}: expected tcp:HOST:PORT")
    return parse_endpoint(text, option, "tcp", listening=True)
