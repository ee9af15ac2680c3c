"""Offboard / guided setpoints: SET_POSITION_TARGET_LOCAL_NED, SET_POSITION_TARGET_GLOBAL_INT,
SET_ATTITUDE_TARGET -- as ArduCopter's GUIDED mode takes them.

Accepted type_mask combinations (bits 0-2 position, 3-5 velocity, 6-8
acceleration; a group counts as given only when none of its bits is set):
position; velocity; position + velocity; acceleration; velocity +
acceleration; each with yaw or yaw rate or neither.  Anything else, a frame we
do not handle, a non-finite number or an absurd value is ignored with a
STATUSTEXT (rate-limited) and never reaches the controller.
"""

from __future__ import annotations

import math

from autopilot.geo import global_to_ned, latlng_valid
from autopilot.interfaces import Vehicle
from autopilot.mavlink.codec import Message, mavlink
from autopilot.mavlink.context import Context
from autopilot.modes.guided import Guided, GuidedSub
from autopilot.ratelimit import ReasonLimiter
from autopilot.rotation import quat_to_euler
from autopilot.severity import SEV_WARNING

POS_IGNORE = 0b000000111
VEL_IGNORE = 0b000111000
ACC_IGNORE = 0b111000000
YAW_IGNORE = 1 << 10
YAW_RATE_IGNORE = 1 << 11

MAX_DISTANCE = 50_000.0      # [m] horizontally from the EKF origin
MAX_ALTITUDE = 10_000.0      # [m] above home
MAX_SPEED = 100.0            # [m/s]
MAX_ACCEL = 50.0             # [m/s^2]
MAX_YAW_RATE = 20.0          # [rad/s]
#: a vector [m, m/s or m/s^2], NED or body frame
Vec3 = tuple[float, float, float]

TEXT_INTERVAL_US = 2_000_000



class SetpointTexts(ReasonLimiter):
    """The setpoint refusals said lately (one STATUSTEXT per reason every TEXT_INTERVAL_US): the setpoint
    microservice's state, kept for all channels."""

    def __init__(self) -> None:
        super().__init__(TEXT_INTERVAL_US)


LOCAL_FRAMES = (mavlink.MAV_FRAME_LOCAL_NED, mavlink.MAV_FRAME_LOCAL_OFFSET_NED, mavlink.MAV_FRAME_BODY_NED,
                mavlink.MAV_FRAME_BODY_OFFSET_NED)
GLOBAL_FRAMES = (mavlink.MAV_FRAME_GLOBAL, mavlink.MAV_FRAME_GLOBAL_INT, mavlink.MAV_FRAME_GLOBAL_RELATIVE_ALT,
                 mavlink.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT, mavlink.MAV_FRAME_GLOBAL_TERRAIN_ALT,
                 mavlink.MAV_FRAME_GLOBAL_TERRAIN_ALT_INT)


class Rejected(Exception):
    """A setpoint that must not reach the controller; the message says why."""


def _ignore(ctx: Context, why: str) -> list[Message]:
    """STATUSTEXT about an ignored setpoint, at most one per reason every 2 s (offboard streams at 20 Hz)."""
    if ctx.gcs.service(SetpointTexts).allow(why, ctx.fw.time_us):
        ctx.fw.statustext(SEV_WARNING, f"Setpoint ignored: {why}")
    return []


def _finite(*values: float) -> None:
    if not all(math.isfinite(v) for v in values):
        raise Rejected("non-finite value")


def _groups(mask: int) -> tuple[bool, bool, bool]:
    return not mask & POS_IGNORE, not mask & VEL_IGNORE, not mask & ACC_IGNORE


def _check_limits(fw: Vehicle, pos: Vec3 | None, vel: Vec3 | None, acc: Vec3 | None) -> None:
    if pos is not None:
        if math.hypot(pos[0], pos[1]) > MAX_DISTANCE:
            raise Rejected(f"target {math.hypot(pos[0], pos[1]) / 1000:.0f} km away")
        alt = fw.home_ned[2] - pos[2]
        if alt > MAX_ALTITUDE:
            raise Rejected(f"target {alt:.0f} m above home")
        if alt < 0.0:
            raise Rejected("target below home")
    if vel is not None and math.sqrt(sum(v * v for v in vel)) > MAX_SPEED:
        raise Rejected("velocity above 100 m/s")
    if acc is not None and math.sqrt(sum(a * a for a in acc)) > MAX_ACCEL:
        raise Rejected("acceleration above 50 m/s/s")


def _yaw(fw: Vehicle, msg: Message, frame_relative: bool) -> tuple[float | None, float | None]:
    yaw = None if msg.type_mask & YAW_IGNORE else msg.yaw
    rate = None if msg.type_mask & YAW_RATE_IGNORE else msg.yaw_rate
    if yaw is not None:
        _finite(yaw)
        if frame_relative:
            yaw += fw.est.yaw
    if rate is not None:
        _finite(rate)
        if abs(rate) > MAX_YAW_RATE:
            raise Rejected("yaw rate above 20 rad/s")
    return yaw, rate


def _apply(ctx: Context, pos: Vec3 | None, vel: Vec3 | None, acc: Vec3 | None, yaw: float | None,
           rate: float | None) -> list[Message]:
    fw = ctx.fw
    _check_limits(fw, pos, vel, acc)
    if pos is not None and (vel is not None or acc is None):
        why = fw.guided_position(pos, yaw, rate, vel_ned=vel)
        if why:
            raise Rejected(why)
    elif pos is None and (vel is not None or acc is not None):
        fw.guided_velocity(vel, acc, yaw, rate)
    else:
        raise Rejected("type_mask asks for nothing")
    return []


def _rotate_body(fw: Vehicle, v: Vec3) -> Vec3:
    c, s = fw.est.cos_yaw, fw.est.sin_yaw
    return (c * v[0] - s * v[1], s * v[0] + c * v[1], v[2])


def handle_SET_POSITION_TARGET_LOCAL_NED(ctx: Context, msg: Message) -> list[Message]:
    fw = ctx.fw
    if not fw.mode.accepts_position_targets:
        return _ignore(ctx, f"not in GUIDED ({fw.mode.name})")
    frame = msg.coordinate_frame
    if frame not in LOCAL_FRAMES:
        return _ignore(ctx, f"frame {frame} not supported")
    use_pos, use_vel, use_acc = _groups(msg.type_mask)
    try:
        pos = vel = acc = None
        body = frame in (mavlink.MAV_FRAME_BODY_NED, mavlink.MAV_FRAME_BODY_OFFSET_NED)
        if use_pos:
            _finite(msg.x, msg.y, msg.z)
            pos = (msg.x, msg.y, msg.z)
            if body:
                pos = _rotate_body(fw, pos)
            if frame != mavlink.MAV_FRAME_LOCAL_NED:
                pos = (pos[0] + fw.est.x, pos[1] + fw.est.y, pos[2] + fw.est.z)
        if use_vel:
            _finite(msg.vx, msg.vy, msg.vz)
            vel = (msg.vx, msg.vy, msg.vz)
            if body:
                vel = _rotate_body(fw, vel)
        if use_acc:
            _finite(msg.afx, msg.afy, msg.afz)
            acc = (msg.afx, msg.afy, msg.afz)
            if body:
                acc = _rotate_body(fw, acc)
        yaw, rate = _yaw(fw, msg, frame == mavlink.MAV_FRAME_BODY_OFFSET_NED)
        return _apply(ctx, pos, vel, acc, yaw, rate)
    except Rejected as exc:
        return _ignore(ctx, str(exc))


def handle_SET_POSITION_TARGET_GLOBAL_INT(ctx: Context, msg: Message) -> list[Message]:
    fw = ctx.fw
    if not fw.mode.accepts_position_targets:
        return _ignore(ctx, f"not in GUIDED ({fw.mode.name})")
    frame = msg.coordinate_frame
    if frame not in GLOBAL_FRAMES:
        return _ignore(ctx, f"frame {frame} not supported")
    use_pos, use_vel, use_acc = _groups(msg.type_mask)
    try:
        pos = vel = acc = None
        if use_pos:
            lat, lon = msg.lat_int * 1e-7, msg.lon_int * 1e-7
            _finite(msg.alt)
            if not latlng_valid(lat, lon):
                raise Rejected("latitude/longitude out of range")
            if frame in (mavlink.MAV_FRAME_GLOBAL, mavlink.MAV_FRAME_GLOBAL_INT):
                alt_amsl = msg.alt
            else:
                alt_amsl = fw.home.alt_amsl + msg.alt       # relative, or terrain (flat at home)
            pos = global_to_ned(fw.origin, lat, lon, alt_amsl)
        if use_vel:
            _finite(msg.vx, msg.vy, msg.vz)
            vel = (msg.vx, msg.vy, msg.vz)
        if use_acc:
            _finite(msg.afx, msg.afy, msg.afz)
            acc = (msg.afx, msg.afy, msg.afz)
        yaw, rate = _yaw(fw, msg, False)
        return _apply(ctx, pos, vel, acc, yaw, rate)
    except Rejected as exc:
        return _ignore(ctx, str(exc))


# SET_ATTITUDE_TARGET type_mask bits
ROLL_RATE_IGNORE, PITCH_RATE_IGNORE, YAW_RATE_IGNORE_ATT = 1, 2, 4
THRUST_IGNORE, ATTITUDE_IGNORE = 64, 128


def handle_SET_ATTITUDE_TARGET(ctx: Context, msg: Message) -> list[Message]:
    """Attitude (quaternion) and/or body rates with thrust read as a climb rate, as ArduCopter's default:
    thrust 0.5 holds altitude, 1 climbs at WPNAV_SPEED_UP, 0 descends at WPNAV_SPEED_DN."""
    fw = ctx.fw
    g = fw.mode
    if not g.accepts_attitude_targets:             # GUIDED or GUIDED_NOGPS
        return _ignore(ctx, f"not in GUIDED ({fw.mode.name})")
    assert isinstance(g, Guided)
    mask = msg.type_mask
    rates_given = [not mask & b for b in (ROLL_RATE_IGNORE, PITCH_RATE_IGNORE, YAW_RATE_IGNORE_ATT)]
    try:
        if mask & ATTITUDE_IGNORE and not any(rates_given):
            raise Rejected("attitude target asks for nothing")
        thrust = 0.5 if mask & THRUST_IGNORE else msg.thrust
        _finite(thrust, *msg.q, msg.body_roll_rate, msg.body_pitch_rate, msg.body_yaw_rate)
        if not 0.0 <= thrust <= 1.0:
            raise Rejected("thrust must be 0..1")
        if mask & ATTITUDE_IGNORE:
            roll, pitch, yaw = fw.targets.roll, fw.targets.pitch, fw.targets.yaw
            if g.sub is not GuidedSub.ANGLE:
                roll, pitch, yaw = fw.est.roll, fw.est.pitch, fw.est.yaw
        else:
            w, x, y, z = msg.q
            n = math.sqrt(w * w + x * x + y * y + z * z)
            if not 0.5 < n < 1.5:
                raise Rejected("quaternion is not a rotation")
            w, x, y, z = w / n, x / n, y / n, z / n
            roll, pitch, yaw = quat_to_euler(w, x, y, z)
        rates = (msg.body_roll_rate if rates_given[0] else 0.0, msg.body_pitch_rate if rates_given[1] else 0.0,
                 msg.body_yaw_rate if rates_given[2] else 0.0)
        if any(abs(r) > MAX_YAW_RATE for r in rates):
            raise Rejected("body rate above 20 rad/s")
        xy, up, dn, _, _ = fw.nav_speeds()
        climb = (thrust - 0.5) * 2.0 * (up if thrust >= 0.5 else dn)
        fw.set_attitude_target(roll, pitch, yaw, climb, rates if mask & ATTITUDE_IGNORE else None)
        return []
    except Rejected as exc:
        return _ignore(ctx, str(exc))


HANDLERS = {
    "SET_POSITION_TARGET_LOCAL_NED": handle_SET_POSITION_TARGET_LOCAL_NED,
    "SET_POSITION_TARGET_GLOBAL_INT": handle_SET_POSITION_TARGET_GLOBAL_INT,
    "SET_ATTITUDE_TARGET": handle_SET_ATTITUDE_TARGET,
}
