"""One MAVLink channel: a link, its decoder, its encoder and its own stream rates.

Input is taken under a budget: at most :data:`MESSAGES_PER_TICK` messages a loop tick.  What a byte
stream (TCP) delivered beyond it stays buffered for the next tick -- nothing a client sent in order is
lost -- and the transport stops reading its socket while the link has a backlog, so a flood waits in
(and overflows) the kernel's buffers, never in ours.  A datagram link takes whole datagrams; messages of a
datagram beyond the budget are kept for the next tick too.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterator

from autopilot.hal import Link
from autopilot.mavlink import codec
from autopilot.mavlink.codec import Message
from autopilot.mavlink.streamed import StreamTables
from autopilot.mavlink.streams import StreamState

MESSAGES_PER_TICK = 32        # per channel: 12,800 messages a second of simulated time at 400 Hz
STREAM_MESSAGES_PER_TICK = 32  # telemetry a channel sends per tick at most (12,800/s; the defaults are ~60/s,
                               # 27 of them due together once a second)


class Channel:
    def __init__(self, index: int, link: Link, sysid: int, stream_defaults: dict[int, int], now_us: int,
                 tables: StreamTables | None = None):
        """``tables``: the vehicle's streamed telemetry, where this channel takes a row (default: its own)."""
        self.index = index
        self.link = link
        self.decoder = codec.FrameDecoder()
        self.encoder = codec.new_encoder(sysid, link.write)
        self.tables = tables if tables is not None else StreamTables(1)
        self.row = self.tables.open(sysid, STREAM_MESSAGES_PER_TICK, now_us)
        self.streams = StreamState(stream_defaults, now_us, STREAM_MESSAGES_PER_TICK, self.tables, self.row)
        self.param_queue: deque[int] = deque()      # parameter indices still to send for a list request
        self.deprecation_warned: tuple[str, int] | None = None   # (message, time_us) last said deprecated
        self.peers: dict[tuple[int, int], int] = {}   # (sysid, compid) -> time_us last heard
        self.packets_in = 0
        self.rejected_in = 0                          # good frames refused by policy (signing, sender)


    def messages(self, budget: int = MESSAGES_PER_TICK,
                 only: frozenset[int] | None = None) -> Iterator[tuple[Message, bytes]]:
        """Up to ``budget`` decoded ``(message, frame)`` pairs that arrived on the link; with ``only``, those in
        order as long as the next one's id is in it (the rest stay buffered, in order)."""
        dec = self.decoder
        datagram = self.link.datagram
        while budget > 0:
            if only is not None:
                if not dec.buffered:
                    if datagram:
                        dec.clear()
                    data = self.link.read_one()
                    if data is None:
                        return
                    dec.feed(data)
                msgid = dec.peek_id()
                if msgid is not None and msgid not in only:
                    return
            got = dec.next()
            if got is None:
                if datagram:
                    dec.clear()                # a datagram never splits a packet: its tail is garbage
                data = self.link.read_one()
                if data is None:
                    return
                dec.feed(data)
                continue
            budget -= 1
            self.packets_in += 1
            yield got

    def input_pending(self) -> bool:
        """Input waits on the link, or in the decoder."""
        return bool(self.link.pending() or self.decoder.buffered)

    def pack(self, msg: Message) -> bytes:
        """``msg`` as bytes on this channel (sequence number and signature included), not yet sent.

        Raises whatever packing raises (a field that does not fit its type): callers pack replies inside
        their error boundary and only then write them.
        """
        enc = self.encoder
        try:
            buf = codec.pack_unsigned(msg, enc)
        except OverflowError:            # a float beyond float32: C's cast makes it an infinity, and so do we
            codec.saturate_floats(msg)
            buf = codec.pack_unsigned(msg, enc)
        enc.seq = (enc.seq + 1) % 256
        return buf

    def pack_as(self, msg: Message, packet: bytes) -> bytes:
        """:meth:`pack` of ``msg``, which another channel packed as ``packet``: the same bytes with this
        channel's sequence number (packed afresh when that cannot be done: signing, MAVLink 1)."""
        enc = self.encoder
        if enc.signing.sign_outgoing:
            return self.pack(msg)
        if packet[0] == codec.STX_V2 and packet[4] == enc.seq and not packet[2]:
            out: bytes | None = packet          # (the same sequence number: the very bytes)
        else:
            out = codec.resequenced(packet, enc.seq, msg.crc_extra)
        if out is None:
            return self.pack(msg)
        enc.seq = (enc.seq + 1) % 256
        return out

    def write(self, packet: bytes) -> None:
        self.link.write(packet)

    def send(self, msg: Message) -> None:
        self.write(self.pack(msg))
