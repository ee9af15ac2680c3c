"""One MAVLink channel: a link, its decoder, its encoder and its own stream rates."""

from __future__ import annotations

from collections import deque

from autopilot.hal import Link
from autopilot.mavlink import codec
from autopilot.mavlink.streams import StreamState


class Channel:
    def __init__(self, index: int, link: Link, sysid: int, stream_defaults: dict[int, int], now_us: int):
        self.index = index
        self.link = link
        self.parser = codec.new_parser()
        self.encoder = codec.new_encoder(sysid, link.write)
        self.streams = StreamState(stream_defaults, now_us)
        self.param_queue: deque[int] = deque()      # parameter indices still to send for a list request
        self.peers: dict[tuple[int, int], int] = {}   # (sysid, compid) -> time_us last heard
        self.bad_packets = 0
        self.packets_in = 0
        self.packets_out = 0

    def decode(self, data: bytes) -> list:
        if self.link.datagram and self.parser.buf_len():
            # a datagram link never splits a packet: what a bad datagram left behind must not eat the next one
            self.parser = codec.new_parser()
        try:
            msgs = self.parser.parse_buffer(data) or []
        except Exception:  # noqa: BLE001 - a malformed datagram must never reach the loop
            self.parser = codec.new_parser()
            self.bad_packets += 1
            return []
        good = []
        for m in msgs:
            if m.get_type() == "BAD_DATA":
                self.bad_packets += 1
            else:
                good.append(m)
        self.packets_in += len(good)
        return good

    def pack(self, msg) -> bytes:
        """``msg`` as bytes on this channel (sequence number and signature included), not yet sent.

        Raises whatever packing raises (a field that does not fit its type): callers pack replies inside
        their error boundary and only then write them.
        """
        enc = self.encoder
        buf = msg.pack(enc)
        enc.seq = (enc.seq + 1) % 256
        return bytes(buf)

    def write(self, packet: bytes) -> None:
        self.link.write(packet)
        self.packets_out += 1

    def send(self, msg) -> None:
        self.write(self.pack(msg))
