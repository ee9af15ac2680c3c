"""Log download: LOG_REQUEST_LIST / LOG_ENTRY, LOG_REQUEST_DATA / LOG_DATA, LOG_ERASE, LOG_REQUEST_END.

As ArduPilot's AP_Logger_MAVLinkLogTransfer.cpp: refused while armed ("Disarm for log download", said once
until a request comes disarmed); one transfer at a time, on one channel ("Log download in progress" to the
others); logs numbered 1..N oldest first, LOG_ENTRY id 0 with num_logs 0 when there are none; LOG_DATA in
90-byte pieces, up to 40 a loop as on SITL (and what the link can take), a short or empty piece ending the
transfer; a request for a log that does not exist ends the current transfer and is not answered.
"""

from __future__ import annotations

from collections.abc import Callable

from autopilot.interfaces import Vehicle
from autopilot.mavlink.channel import Channel
from autopilot.mavlink.codec import Message, mavlink
from autopilot.mavlink.context import Context
from autopilot.mavlink.telemetry import msg_STATUSTEXT
from autopilot.severity import SEV_ERROR, SEV_INFO

DATA_LEN = 90                 # MAVLINK_MSG_LOG_DATA_FIELD_DATA_LEN
SENDS_PER_TICK = 40           # handle_log_sending's num_sends on SITL
IDLE, LISTING, SENDING = 0, 1, 2


class LogTransfer:
    """One download in progress (AP_Logger's _log_sending_link and friends)."""

    def __init__(self) -> None:
        self.activity = IDLE
        self.channel: Channel | None = None      # the link the download goes to
        self.warned_disarm = False
        self.num_logs = 0
        self.next_entry = self.last_entry = 0
        self.entries: list[tuple[int, int]] = []       # (size, time_utc) per log, as listed
        self.log_id = 0
        self.size = 0
        self.offset = 0
        self.remaining = 0

    def end(self) -> None:
        self.activity = IDLE
        self.channel = None


LogHandler = Callable[[Context, LogTransfer, Message], list[Message]]


def _disarmed_only(handler: LogHandler) -> Callable[[Context, Message], list[Message]]:
    """AP_Logger::handle_log_message: armed, every log request is dropped, the first one with a text."""
    def guarded(ctx: Context, msg: Message) -> list[Message]:
        lt = ctx.gcs.service(LogTransfer)
        if ctx.fw.armed:
            if not lt.warned_disarm:
                lt.warned_disarm = True
                return msg_STATUSTEXT(SEV_ERROR, "Disarm for log download")
            return []
        lt.warned_disarm = False
        replies: list[Message] = handler(ctx, lt, msg)
        return replies
    guarded.__name__ = handler.__name__
    return guarded


def _logs(fw: Vehicle) -> list[tuple[int, int]]:
    fw.logger.flush(fw)                   # what is buffered counts: sizes are the bytes a download gets
    store = fw.logger.store
    return store.logs() if store is not None else []


@_disarmed_only
def handle_LOG_REQUEST_LIST(ctx: Context, lt: LogTransfer, msg: Message) -> list[Message]:
    if lt.channel is not None:
        return msg_STATUSTEXT(SEV_INFO, "Log download in progress")
    lt.entries = _logs(ctx.fw)
    lt.num_logs = len(lt.entries)
    if lt.num_logs == 0:
        lt.next_entry = lt.last_entry = 0
    else:
        lt.next_entry = max(1, msg.start)
        lt.last_entry = min(msg.end, lt.num_logs)
    lt.activity, lt.channel = LISTING, ctx.channel
    _send_listing(lt)
    return []


@_disarmed_only
def handle_LOG_REQUEST_DATA(ctx: Context, lt: LogTransfer, msg: Message) -> list[Message]:
    if lt.channel is not None:
        # MAVProxy streams requests while it fills gaps: only another channel is told (as ArduPilot)
        return [] if lt.channel is ctx.channel else msg_STATUSTEXT(SEV_INFO, "Log download in progress")
    if lt.activity != SENDING or lt.log_id != msg.id:
        entries = _logs(ctx.fw)
        if not 1 <= msg.id <= len(entries):
            lt.end()                      # a log that is not there: the current transfer ends, no answer
            return []
        lt.log_id = msg.id
        lt.size = entries[msg.id - 1][0]
    lt.offset = msg.ofs
    lt.remaining = min(max(0, lt.size - msg.ofs), msg.count)
    lt.activity, lt.channel = SENDING, ctx.channel
    send_pending(ctx.fw, lt, SENDS_PER_TICK)
    return []


@_disarmed_only
def handle_LOG_ERASE(ctx: Context, lt: LogTransfer, msg: Message) -> list[Message]:
    why = ctx.fw.logger.erase(ctx.fw)
    if why:
        ctx.fw.statustext(SEV_ERROR, why)
    return []


@_disarmed_only
def handle_LOG_REQUEST_END(ctx: Context, lt: LogTransfer, msg: Message) -> list[Message]:
    lt.end()
    return []


def _send_listing(lt: LogTransfer) -> None:
    # a start past the end (start > end) gets one entry for that number, empty, as get_log_info gives it; then
    # the listing ends (ArduPilot would count on through 65535 to reach the end)
    size, time_utc = lt.entries[lt.next_entry - 1] if 1 <= lt.next_entry <= len(lt.entries) else (0, 0)
    assert lt.channel is not None, "a listing without a link"
    lt.channel.send(mavlink.MAVLink_log_entry_message(lt.next_entry, lt.num_logs, lt.last_entry,
                                                      time_utc & 0xFFFFFFFF, size & 0xFFFFFFFF))
    if lt.next_entry >= lt.last_entry:
        lt.end()
    else:
        lt.next_entry += 1


def send_pending(fw: Vehicle, lt: LogTransfer, limit: int = SENDS_PER_TICK) -> None:
    """Once a loop (gcs_send): the next LOG_ENTRY, or up to ``limit`` LOG_DATA as the link has room."""
    ch = lt.channel
    if ch is None or fw.armed:
        return
    link = ch.link
    if lt.activity == LISTING:
        room = link.bulk_room()
        if room is None or room > 0:
            _send_listing(lt)
            link.take_bulk()
        return
    store = fw.logger.store
    for _ in range(limit):
        room = link.bulk_room()
        if lt.activity != SENDING or (room is not None and room <= 0):
            return
        n = min(lt.remaining, DATA_LEN)
        try:
            data = store.read(lt.log_id, lt.offset, n) if store is not None and n else b""
        except OSError:
            data = b""                    # reported as the end of the log, as ArduPilot does on a read error
        ch.send(mavlink.MAVLink_log_data_message(lt.log_id, lt.offset & 0xFFFFFFFF, len(data),
                                                 data.ljust(DATA_LEN, b"\0")))
        link.take_bulk()
        lt.offset += len(data)
        lt.remaining -= len(data)
        if len(data) < DATA_LEN or lt.remaining == 0:
            lt.end()


HANDLERS = {
    "LOG_REQUEST_LIST": handle_LOG_REQUEST_LIST,
    "LOG_REQUEST_DATA": handle_LOG_REQUEST_DATA,
    "LOG_ERASE": handle_LOG_ERASE,
    "LOG_REQUEST_END": handle_LOG_REQUEST_END,
}
