"""Hardware-abstraction boundary between the firmware and whatever drives it.

The firmware (:mod:`autopilot.firmware`) receives a :class:`SensorReadings` every
loop tick and answers with :class:`ActuatorCommands`.  Nothing else crosses.

Conventions (the single reference; `autopilot/mixer.py` holds the motor diagram):

* Local frame NED: x north, y east, z down, origin at home on the ground [m].
* Body frame FRD: x forward, y right, z down.
* Attitude: ZYX Euler angles (yaw psi, then pitch theta, then roll phi) of the
  rotation ``R_ned_frd`` that maps body vectors to NED: ``v_ned = R_ned_frd @ v_frd``.
  Positive roll = right side down, positive pitch = nose up, positive yaw =
  nose turning east (clockwise seen from above).
* Body rates ``(p, q, r)`` are the FRD components of the angular velocity [rad/s].
* SI units everywhere; a non-SI quantity carries its unit as a suffix
  (``yaw_deg``, ``time_us``, ``lat_e7``).
* Time is an integer count of microseconds of simulated time.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass
from typing import Any, NamedTuple, Protocol, runtime_checkable

from autopilot.layout import Layout

Vec3 = tuple[float, float, float]


class GpsFix(NamedTuple):
    """A GPS receiver's solution, as AP_GPS gets it from the receiver (its fix describes the vehicle
    ``lag`` before it arrives)."""

    fix_type: int        # GPS_FIX_TYPE: 0 no GPS, 1 no fix, 2 2D, 3 3D
    num_sats: int
    hdop: float          # horizontal dilution of precision (1.21 in ArduPilot SITL)
    lat_deg: float
    lon_deg: float
    alt_amsl: float      # [m]
    vel_ned: Vec3        # [m/s]


@dataclass(frozen=True, slots=True)
class SensorReadings:
    """What the flight controller's sensors report at ``time_us``.

    The sensors -- IMU, compass, barometer and GPS -- are what the firmware's estimator flies on
    (AHRS_EKF_TYPE 3).  The first fields are the simulator's own state, which ArduPilot's SITL hands its
    firmware too (``sitl->state``): the SIM AHRS backend (AHRS_EKF_TYPE 10) flies on it, and SIMSTATE and
    AHRS2 report it.
    """

    time_us: int
    roll: float          # [rad] the simulator's attitude
    pitch: float         # [rad]
    yaw: float           # [rad], in (-pi, pi]
    rate_frd: Vec3       # body rates p, q, r [rad/s] (true)
    accel_frd: Vec3      # true specific force [m/s^2] (level at rest: (0, 0, -g))
    pos_ned: Vec3        # true position relative to home [m]
    vel_ned: Vec3        # true velocity [m/s]
    rc_pwm: tuple[int, ...] = ()   # a new RC receiver frame, PWM per channel from 1 [us]; () = none this tick
    gyro_frd: Vec3 = (0.0, 0.0, 0.0)     # the IMU's gyro [rad/s]
    imu_accel_frd: Vec3 = (0.0, 0.0, 0.0)   # the IMU's accelerometer [m/s^2]
    mag_frd: Vec3 = (0.0, 0.0, 0.0)      # the compass [gauss]
    pressure_pa: float = 101325.0        # the barometer [Pa]
    temperature_c: float = 25.0          # [degC]
    gps: GpsFix | None = None            # a fix that arrived this period, else None
    battery_v: float = 0.0               # the battery monitor's voltage [V] and current [A]
    battery_a: float = 0.0
    baro_new: bool = True                # the pressure is a new sample
    mag_new: bool = True                 # the compass reading is a new sample


def wrap_pi(angle: float) -> float:
    """An angle [rad] in (-pi, pi], the shortest way round: the one angle wrap of both sides (the
    firmware's loops, the simulated AHRS).  An angle already in range comes back unchanged; another goes
    through Python's float ``%`` (C's fmod moved into [0, 2 pi)), which numba compiles the same."""
    if -math.pi < angle <= math.pi:
        return angle
    a = (angle + math.pi) % (2.0 * math.pi)
    if a <= 0.0:
        a += 2.0 * math.pi
    return a - math.pi


#: The readings as one flat float array (the compiled flight core's, ``autopilot/core.py``): the offsets of
#: the simulator's state -- roll, pitch, yaw [rad], the rates p, q, r [rad/s], the specific force FRD
#: [m/s^2], the position and the velocity NED [m, m/s] -- then the sensors: gyro [rad/s] and accelerometer
#: [m/s^2] FRD, compass FRD [gauss], pressure [Pa], temperature [degC], and the GPS: 1.0 when a fix arrived
#: this period, its fix type, satellites, HDOP, latitude and longitude [deg], altitude AMSL [m], velocity
#: NED [m/s]; the battery's voltage [V] and current [A] -- :class:`SensorReadings`' fields in their order, RC
#: frames apart.
READINGS = Layout("the HAL's flat readings")
R_ROLL, R_PITCH, R_YAW = READINGS.fields_of("R_ROLL", "R_PITCH", "R_YAW")
R_RATE = READINGS.field("R_RATE", 3)
R_ACCEL = READINGS.field("R_ACCEL", 3)
R_POS = READINGS.field("R_POS", 3)
R_VEL = READINGS.field("R_VEL", 3)
R_GYRO = READINGS.field("R_GYRO", 3)
R_IMU_ACCEL = READINGS.field("R_IMU_ACCEL", 3)
R_MAG = READINGS.field("R_MAG", 3)
R_PRESSURE, R_TEMPERATURE = READINGS.fields_of("R_PRESSURE", "R_TEMPERATURE")
R_GPS_NEW, R_GPS_FIX, R_GPS_SATS, R_GPS_HDOP, R_GPS_LAT, R_GPS_LON, R_GPS_ALT = READINGS.fields_of(
    "R_GPS_NEW", "R_GPS_FIX", "R_GPS_SATS", "R_GPS_HDOP", "R_GPS_LAT", "R_GPS_LON", "R_GPS_ALT")
R_GPS_VEL = READINGS.field("R_GPS_VEL", 3)
R_BATTERY_V, R_BATTERY_A = READINGS.fields_of("R_BATTERY_V", "R_BATTERY_A")
R_BARO_NEW = READINGS.field("R_BARO_NEW")    # 1.0: the barometer took a new sample this period
R_MAG_NEW = READINGS.field("R_MAG_NEW")      # 1.0: the compass took a new sample this period (100 Hz, as AP_Compass_SITL's)
READINGS_LEN = READINGS.size


def flat_readings(s: SensorReadings) -> list[float]:
    """:class:`SensorReadings` as the flat readings (RC frames apart)."""
    fix = s.gps
    gps = [0.0] * 10 if fix is None else [1.0, float(fix.fix_type), float(fix.num_sats), fix.hdop, fix.lat_deg,
                                          fix.lon_deg, fix.alt_amsl, *fix.vel_ned]
    return [s.roll, s.pitch, s.yaw, *s.rate_frd, *s.accel_frd, *s.pos_ned, *s.vel_ned, *s.gyro_frd,
            *s.imu_accel_frd, *s.mag_frd, s.pressure_pa, s.temperature_c, *gps, s.battery_v, s.battery_a,
            1.0 if s.baro_new else 0.0, 1.0 if s.mag_new else 0.0]


@dataclass(frozen=True, slots=True)
class ActuatorCommands:
    """Rotor speed commands [rad/s] in the motor order of :mod:`autopilot.mixer`.

    A speed of 0 means the motor is stopped (disarmed).
    """

    time_us: int
    rotor_speed: tuple[float, float, float, float]
    armed: bool


#: ADSB_VEHICLE's flags (MAVLink's ADSB_FLAGS)
ADSB_VALID_COORDS, ADSB_VALID_ALTITUDE, ADSB_VALID_HEADING, ADSB_VALID_VELOCITY = 1, 2, 4, 8
ADSB_VALID_CALLSIGN, ADSB_VALID_SQUAWK, ADSB_SIMULATED = 16, 32, 64


@dataclass(frozen=True, slots=True)
class TrafficReport:
    """One aircraft as an ADS-B receiver reports it: the fields of MAVLink's ADSB_VEHICLE, in its units (what a
    uAvionix transceiver sends the autopilot, and what AP_ADSB keeps)."""

    icao_address: int          # 24-bit ICAO address
    lat_e7: int                # [degE7]
    lon_e7: int                # [degE7]
    altitude_mm: int           # [mm] (altitude_type: 0 pressure altitude, 1 geometric, GNSS)
    heading_cdeg: int          # course over ground [cdeg], 0..35999
    hor_velocity_cms: int      # [cm/s]
    ver_velocity_cms: int      # [cm/s], positive up
    flags: int                 # ADSB_VALID_* and ADSB_SIMULATED
    tslc_s: int = 0            # time since the last communication with the aircraft [s]
    altitude_type: int = 1
    callsign: str = ""
    emitter_type: int = 14     # ADSB_EMITTER_TYPE_UAV
    squawk: int = 1200


@runtime_checkable
class TrafficReceiver(Protocol):
    """The ADS-B receiver the firmware reads (AP_ADSB's backend): what it heard since the last call."""

    def reports(self) -> list[TrafficReport]: ...


class Link:
    """A byte pipe between the firmware's GCS and one transport endpoint (a UART in ArduPilot's HAL).

    The transport pushes what it receives with :meth:`deliver` and drains what
    the firmware wrote with :meth:`drain`; the firmware uses :meth:`read` and
    :meth:`write`.  Bulk messages (parameter lists, log downloads) go as fast as the transport can take
    them -- like a UART's free transmit space, this is the link's physical capacity, not the firmware's
    clock: the transport grants room (:meth:`grant_bulk`), the firmware takes from it (:meth:`bulk_room`,
    :meth:`take_bulk`), and each side writes only its own count.
    """

    def __init__(self, name: str, datagram: bool = True):
        self.name = name
        self.datagram = datagram          # True: every delivery holds whole packets (UDP); False: a byte stream
        self._rx: deque[bytes] = deque()
        self._tx: list[bytes] = []               # what the firmware wrote, in order: frames, or blocks of frames
        self._blocks: dict[int, list[int]] = {}   # a block's index in _tx -> where each of its frames ends
        self._bulk_granted: int | None = None   # (transport) room for bulk messages now; None: no limit
        self._bulk_taken = 0                    # (firmware) bulk messages written since the grant
        self.signing_exempt = False       # True: unsigned messages are taken here even with signing on
        self.on_accept = None             # transport-side taps (flight logs): called with the bytes of each
        self.on_write = None              # packet the firmware accepted, and of each packet it wrote
        self.on_write_frames = None       # (and of each block of frames: bytes, their ends, their periods' times)

    # transport side
    def deliver(self, data: bytes) -> None:
        self._rx.append(bytes(data))

    def grant_bulk(self, room: int | None) -> None:
        """Room for ``room`` bulk messages now (None: no limit); what was taken counts from here."""
        self._bulk_granted, self._bulk_taken = room, 0

    def bulk_taken(self) -> int:
        """Bulk messages the firmware wrote since the last grant."""
        return self._bulk_taken

    def pending(self) -> int:
        """Deliveries the firmware has not read yet (a transport stops reading its socket past a few)."""
        return len(self._rx)

    def drain(self) -> list[bytes]:
        """What the firmware wrote since the last drain: frames, and blocks of whole frames."""
        out, self._tx = self._tx, []
        self._blocks = {}
        return out

    def drain_datagrams(self, max_bytes: int) -> list[bytes]:
        """:meth:`drain` as datagrams of whole frames, each as long as it can be within ``max_bytes`` (ArduPilot
        SITL's UDP ports send what is buffered, in whole MAVLink packets, as one datagram)."""
        chunks, blocks = self._tx, self._blocks
        self._tx, self._blocks = [], {}
        out: list[bytes] = []
        parts: list[bytes] = []
        size = 0
        for i, chunk in enumerate(chunks):
            ends = blocks.get(i)
            if ends is None:
                if size + len(chunk) > max_bytes and parts:
                    out.append(b"".join(parts))
                    parts, size = [], 0
                parts.append(chunk)
                size += len(chunk)
                continue
            start = 0
            while start < len(chunk):
                room = max_bytes - size
                cut = start
                for end in ends:                       # the last frame end within the room
                    if end <= start:
                        continue
                    if end - start > room:
                        break
                    cut = end
                if cut == start:
                    if parts:
                        out.append(b"".join(parts))
                        parts, size = [], 0
                        continue
                    cut = next(e for e in ends if e > start)     # (a frame longer than a datagram: alone)
                parts.append(chunk[start:cut])
                size += cut - start
                start = cut
        if parts:
            out.append(b"".join(parts))
        return out

    # firmware side
    def bulk_room(self) -> int | None:
        """How many more bulk messages the transport takes now (None: no limit)."""
        return None if self._bulk_granted is None else self._bulk_granted - self._bulk_taken

    def take_bulk(self) -> None:
        """One bulk message written."""
        self._bulk_taken += 1

    def read(self) -> list[bytes]:
        out = list(self._rx)
        self._rx.clear()
        return out

    def read_one(self) -> bytes | None:
        return self._rx.popleft() if self._rx else None

    def accepted(self, packet: bytes) -> None:
        """The firmware took ``packet`` (a whole, checked MAVLink frame) as input."""
        if self.on_accept is not None:
            self.on_accept(packet)

    def write(self, data: bytes) -> None:
        if self.on_write is not None:
            self.on_write(data)
        self._tx.append(bytes(data))

    def write_frames(self, data: bytes, ends: list[int], times: list[int]) -> None:
        """A block of whole frames (``ends``: where each ends in ``data``; ``times``: the loop period each
        describes [us of simulated time], for the flight logs)."""
        if self.on_write_frames is not None:
            self.on_write_frames(data, ends, times)
        elif self.on_write is not None:
            start = 0
            for end in ends:
                self.on_write(data[start:end])
                start = end
        self._blocks[len(self._tx)] = ends
        self._tx.append(data)


class Storage(Protocol):
    """Where saved parameters live between boots (ArduPilot's eeprom).

    ``save`` either completes before it returns (raising OSError when it cannot) or, when the store's
    ``asynchronous`` is true, takes a ``token`` and reports ``(token, error or None)`` later from
    ``finished()`` (see :mod:`autopilot.persistence`).  ``set_aside(why)``, where a store has it, keeps
    a saved copy the firmware found invalid under another name, so it is never overwritten.
    """

    def load(self) -> dict[str, float]: ...

    def save(self, values: dict[str, float]) -> None: ...


@runtime_checkable
class MissionStorage(Protocol):
    """Where stored missions, fences and rally points live between boots (saved as :class:`Storage`)."""

    def load_missions(self) -> dict[str, list[dict[str, Any]]]: ...

    def save_missions(self, missions: dict[str, list[dict[str, Any]]]) -> None: ...


@runtime_checkable
class KeyStorage(Protocol):
    """Where the MAVLink signing key and its timestamp live between boots (saved as :class:`Storage`)."""

    def load_key(self) -> tuple[bytes, int] | None: ...

    def save_key(self, key_and_timestamp: tuple[bytes, int]) -> None: ...


class MemoryStorage:
    """Storage that lives as long as the object (the default: nothing survives the process)."""

    asynchronous = False

    def __init__(self, values: dict[str, float] | None = None):
        self.values = dict(values or {})
        self.missions: dict[str, list[dict[str, Any]]] = {}
        self.signing_key: tuple[bytes, int] | None = None

    def load(self) -> dict[str, float]:
        return dict(self.values)

    def save(self, values: dict[str, float]) -> None:
        self.values = dict(values)

    def load_missions(self) -> dict[str, list[dict[str, Any]]]:
        return {k: list(v) for k, v in self.missions.items()}

    def save_missions(self, missions: dict[str, list[dict[str, Any]]]) -> None:
        self.missions = {k: list(v) for k, v in missions.items()}

    def load_key(self) -> tuple[bytes, int] | None:
        return self.signing_key

    def save_key(self, key_and_timestamp: tuple[bytes, int]) -> None:
        self.signing_key = key_and_timestamp


class LogStore(Protocol):
    """Where the onboard (DataFlash) logs live, oldest first, numbered from 1 (ArduPilot's log directory).

    ``start()`` begins a new log, which becomes the newest and the one ``append`` writes to; ``finish()``
    closes it.  ``logs()`` lists ``(size [bytes], time_utc [s])`` per log; ``read(n, offset, count)`` returns
    up to ``count`` bytes of log ``n`` from ``offset`` (fewer at its end); ``erase()`` deletes them all.
    Writing and erasing raise OSError when the store cannot do it.
    """

    def logs(self) -> list[tuple[int, int]]: ...

    def start(self, time_utc: int) -> None: ...

    def append(self, data: bytes, time_utc: int) -> None: ...

    def finish(self) -> None: ...

    def read(self, number: int, offset: int, count: int) -> bytes: ...

    def erase(self) -> None: ...


class MemoryLogStore:
    """Logs kept in memory (for tests and the in-process harness), at most ``max_logs`` of them."""

    def __init__(self, max_logs: int = 500):
        self.max_logs = max_logs
        self._logs: list[bytearray] = []
        self._times: list[int] = []
        self._open = False

    def logs(self) -> list[tuple[int, int]]:
        return [(len(data), t) for data, t in zip(self._logs, self._times)]

    def start(self, time_utc: int) -> None:
        self._logs.append(bytearray())
        self._times.append(time_utc)
        del self._logs[:-self.max_logs], self._times[:-self.max_logs]
        self._open = True

    def append(self, data: bytes, time_utc: int) -> None:
        if not self._open:
            raise OSError("no log open")
        self._logs[-1] += data
        self._times[-1] = time_utc

    def finish(self) -> None:
        self._open = False

    def read(self, number: int, offset: int, count: int) -> bytes:
        return bytes(self._logs[number - 1][offset:offset + count])

    def erase(self) -> None:
        self._logs.clear()
        self._times.clear()
        self._open = False
