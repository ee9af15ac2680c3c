"""Telemetry streams: per-channel message intervals in simulated time.

ArduPilot's stream groups (REQUEST_DATA_STREAM ids and SRn_* parameters) set
the rate of every message in a group; SET_MESSAGE_INTERVAL sets one message.
Sending is scheduled on absolute due times (``due += interval``), so a
requested rate is delivered exactly over simulated time, on the loop's tick
grid -- and on each interval's own grid of simulated time since boot
(multiples of the interval), whatever the message's first one (sent as soon
as it is due): every channel's Python-built streams and the firmware's 10 Hz
tasks then fall due together, which leaves the periods between them to the
flight core in one run.  The state-only messages keep their schedule in the
arrays the flight core reads (:mod:`autopilot.mavlink.streamed`), which packs
them inside its runs; :class:`StreamState` keeps both kinds' schedules with
one per-tick cap.  ArduPilot's phases are its scheduler's; no client sees them.
"""

from __future__ import annotations

from autopilot.mavlink import codec, streamed
from autopilot.mavlink.codec import mavlink
from autopilot.mavlink.streamed import NEVER_US
from autopilot.mavlink.wire import M_ID
from autopilot.params import ParamSource

#: REQUEST_DATA_STREAM id -> (SRn_ suffix, message names), as ArduCopter groups them.
STREAM_GROUPS: dict[int, tuple[str, tuple[str, ...]]] = {
    mavlink.MAV_DATA_STREAM_RAW_SENSORS: ("RAW_SENS", ("RAW_IMU", "SCALED_PRESSURE")),
    mavlink.MAV_DATA_STREAM_EXTENDED_STATUS: ("EXT_STAT", ("SYS_STATUS", "EXTENDED_SYS_STATE", "POWER_STATUS",
                                                          "MEMINFO", "GPS_RAW_INT", "NAV_CONTROLLER_OUTPUT",
                                                          "MISSION_CURRENT", "FENCE_STATUS",
                                                          "POSITION_TARGET_GLOBAL_INT")),
    mavlink.MAV_DATA_STREAM_RC_CHANNELS: ("RC_CHAN", ("SERVO_OUTPUT_RAW", "RC_CHANNELS", "RC_CHANNELS_RAW")),
    mavlink.MAV_DATA_STREAM_RAW_CONTROLLER: ("RAW_CTRL", ()),
    mavlink.MAV_DATA_STREAM_POSITION: ("POSITION", ("GLOBAL_POSITION_INT", "LOCAL_POSITION_NED",
                                                   "POSITION_TARGET_LOCAL_NED")),
    mavlink.MAV_DATA_STREAM_EXTRA1: ("EXTRA1", ("ATTITUDE", "ATTITUDE_QUATERNION")),
    mavlink.MAV_DATA_STREAM_EXTRA2: ("EXTRA2", ("VFR_HUD",)),
    mavlink.MAV_DATA_STREAM_EXTRA3: ("EXTRA3", ("SYSTEM_TIME", "BATTERY_STATUS", "EKF_STATUS_REPORT",
                                               "VIBRATION", "HOME_POSITION", "TERRAIN_REPORT", "AHRS2", "SIMSTATE")),
}
STREAM_ALL = mavlink.MAV_DATA_STREAM_ALL
SR_CHANNELS = 4



def default_intervals(params: ParamSource, channel_index: int) -> dict[int, int]:
    """Message id -> interval [us] from the SRn_* parameters of a channel."""
    n = min(channel_index, SR_CHANNELS - 1)
    out: dict[int, int] = {}
    for _, (suffix, names) in STREAM_GROUPS.items():
        rate = params[f"SR{n}_{suffix}"]
        if rate > 0:
            for name in names:
                msgid = codec.known_message_id(name)
                interval = int(round(1e6 / rate))
                out[msgid] = min(out.get(msgid, interval), interval)
    return out


class StreamState:
    """The active intervals of one channel and when each message is next due.

    The streamed messages (:data:`autopilot.mavlink.streamed.NAMES`: built and packed in the flight core)
    keep their schedule in the channel's row of the vehicle's :class:`~autopilot.mavlink.streamed.StreamTables`,
    which the flight core reads and advances as it sends them; the others (built in Python by the
    ``gcs_send`` task) keep theirs here.  Both follow the same rules (:func:`streamed.next_due`), and the
    per-tick cap counts both, the longest waiting first."""

    def __init__(self, defaults: dict[int, int], now_us: int = 0, per_tick: int = 0,
                 tables: streamed.StreamTables | None = None, row: int | None = None):
        """``per_tick``: at most this many messages due at once (0: no limit); the rest wait a tick.
        ``tables``, ``row``: where the streamed messages' schedule lives (default: tables of its own)."""
        if tables is None or row is None:
            tables = streamed.StreamTables(1)
            row = tables.open(0, per_tick)
        self.tables = tables
        self.row: int = row
        self.defaults = dict(defaults)
        self._intervals: dict[int, int] = {}         # the Python-built messages' intervals [us] ...
        self._next_due: dict[int, int] = {}          # ... when each is next due ...
        self._last_sent: dict[int, int] = {}         # ... and when it was last due (ids of the dialect only)
        self.per_tick = per_tick
        self._earliest = NEVER_US                    # the first Python-built message due
        for msgid, interval in self.defaults.items():
            self._set(msgid, interval, now_us)

    def _set(self, msgid: int, interval_us: int | None, now_us: int) -> None:
        """A request never makes a message due sooner than one new interval after it was last sent, so
        repeating a rate request (or toggling a stream) cannot send faster than the rate asked for."""
        m = streamed.ROW_OF.get(msgid)
        if m is not None:
            sched = self.tables.sched[self.row]
            if interval_us is None or interval_us <= 0:
                sched[streamed.SC_INTERVAL, m] = 0
            elif int(sched[streamed.SC_INTERVAL, m]) != interval_us:
                sched[streamed.SC_INTERVAL, m] = interval_us
                sent = int(sched[streamed.SC_LAST, m])
                sched[streamed.SC_NEXT, m] = now_us if sent < 0 else max(now_us, sent + interval_us)
            self.tables.earliest(self.row)
            return
        if interval_us is None or interval_us <= 0:
            self._intervals.pop(msgid, None)
            self._next_due.pop(msgid, None)
        elif self._intervals.get(msgid) != interval_us or msgid not in self._next_due:
            self._intervals[msgid] = interval_us
            last = self._last_sent.get(msgid)
            self._next_due[msgid] = now_us if last is None else max(now_us, last + interval_us)
        self._earliest = min(self._next_due.values(), default=NEVER_US)

    @property
    def intervals(self) -> dict[int, int]:
        """Message id -> interval [us] of every message streamed on this channel."""
        sched = self.tables.sched[self.row]
        out = {int(streamed.MESSAGES[m, M_ID]): int(sched[streamed.SC_INTERVAL, m])
               for m in range(streamed.N_STREAMED) if sched[streamed.SC_INTERVAL, m] > 0}
        out.update(self._intervals)
        return out

    def set_defaults(self, defaults: dict[int, int], now_us: int) -> None:
        """New SRn_* rates: each message whose default interval changed goes to it at once (as ArduPilot's
        initialise_message_intervals_for_stream: a rate a client asked for that message gives way); the
        others keep what they have."""
        for msgid in set(self.defaults) | set(defaults):
            new = defaults.get(msgid)
            if self.defaults.get(msgid) != new:
                if new is None:
                    del self.defaults[msgid]
                else:
                    self.defaults[msgid] = new
                self._set(msgid, new, now_us)

    def set_interval(self, msgid: int, interval_us: int, now_us: int) -> None:
        """SET_MESSAGE_INTERVAL semantics: -1 stops, 0 restores the default, > 0 sets [us]."""
        if interval_us == 0:
            self._set(msgid, self.defaults.get(msgid), now_us)
        elif interval_us < 0:
            self._set(msgid, None, now_us)
        else:
            self._set(msgid, interval_us, now_us)

    def interval(self, msgid: int) -> int:
        """MESSAGE_INTERVAL semantics: the interval [us], or -1 when not streamed."""
        return self.intervals.get(msgid, -1)

    def set_group_rate(self, stream_id: int, rate_hz: float, now_us: int) -> bool:
        """REQUEST_DATA_STREAM: set every message of a group (or all) to ``rate_hz`` (0 stops)."""
        if stream_id == STREAM_ALL:
            groups = list(STREAM_GROUPS.values())
            if rate_hz <= 0:
                for msgid in list(self.intervals):
                    self._set(msgid, None, now_us)
        elif stream_id in STREAM_GROUPS:
            groups = [STREAM_GROUPS[stream_id]]
        else:
            return False
        interval = int(round(1e6 / rate_hz)) if rate_hz > 0 else None
        for _, names in groups:
            for name in names:
                self._set(codec.known_message_id(name), interval, now_us)
        return True

    @property
    def next_due_us(self) -> int:
        """When the first message built in Python is due [us of simulated time] (far in the future if none is
        streamed); the flight core sends the streamed ones in its runs, whenever they fall due."""
        return self._earliest

    def due(self, now_us: int) -> list[int]:
        """The Python-built message ids due now, in the order they were waiting; each one's next due time
        moves on by its interval.  The per-tick cap counts the streamed messages due now too (the longest
        waiting first, ties by message id); how many Python took is noted for the flight core, which
        packs the streamed ones chosen in the same period."""
        if now_us < self._earliest:
            return []
        next_due = self._next_due
        due = [(t, msgid) for msgid, t in next_due.items() if t <= now_us]
        if self.per_tick and len(due) + streamed.N_STREAMED > self.per_tick:    # (else the cap cannot bind)
            sched = self.tables.sched[self.row]
            waiting = [(int(sched[streamed.SC_NEXT, m]), int(streamed.MESSAGES[m, M_ID]))
                       for m in range(streamed.N_STREAMED)
                       if sched[streamed.SC_INTERVAL, m] > 0 and sched[streamed.SC_NEXT, m] <= now_us]
            if len(due) + len(waiting) > self.per_tick:
                chosen = set(sorted(due + waiting)[:self.per_tick])
                due = [d for d in due if d in chosen]
        due.sort()
        out = []
        last_sent, intervals = self._last_sent, self._intervals
        for t, msgid in due:
            out.append(msgid)
            last_sent[msgid] = now_us
            next_due[msgid] = streamed.next_due(t, intervals[msgid], now_us)
        self._earliest = min(next_due.values(), default=NEVER_US)
        chan = self.tables.chan[self.row]
        chan[streamed.CH_SPENT], chan[streamed.CH_SPENT_US] = len(out), now_us
        return out
