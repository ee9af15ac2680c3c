"""Rotations, in one place: ZYX Euler angles (roll, pitch, yaw [rad], ArduPilot's 321 order), quaternions
(w, x, y, z, Hamilton, body FRD to earth NED) and the direction-cosine matrix R_ned_frd
(``v_ned = R_ned_frd @ v_frd``).  Plain functions over floats and tuples, for the link layer, the onboard
log and the simulated world; the compiled flight core keeps the same arithmetic written out in its flat
loops (autopilot/core.py, sitl/core/jit.py), where a call per vector would cost more than the maths.
"""

from __future__ import annotations

import math

Rows = tuple[tuple[float, float, float], tuple[float, float, float], tuple[float, float, float]]


def euler_to_quat(roll: float, pitch: float, yaw: float) -> tuple[float, float, float, float]:
    """The quaternion (w, x, y, z) of ZYX Euler angles [rad]."""
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return (cr * cp * cy + sr * sp * sy,
            sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy)


def quat_to_euler(w: float, x: float, y: float, z: float) -> tuple[float, float, float]:
    """ZYX Euler angles [rad] of a unit quaternion (pitch clamped at +-90 deg for rounding past it)."""
    roll = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x))))
    yaw = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return roll, pitch, yaw


def dcm_from_trig(cr: float, sr: float, cp: float, sp: float, cy: float, sy: float) -> Rows:
    """R_ned_frd from the cosines and sines of roll, pitch and yaw (rows)."""
    return (
        (cp * cy, sr * sp * cy - cr * sy, cr * sp * cy + sr * sy),
        (cp * sy, sr * sp * sy + cr * cy, cr * sp * sy - sr * cy),
        (-sp, sr * cp, cr * cp),
    )


def dcm_ned_frd(roll: float, pitch: float, yaw: float) -> Rows:
    """R_ned_frd of ZYX Euler angles [rad] (rows)."""
    return dcm_from_trig(math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch), math.cos(yaw),
                         math.sin(yaw))


def ned_to_frd(r: Rows, v_ned: tuple[float, float, float]) -> tuple[float, float, float]:
    """R_ned_frd^T @ v_ned: an earth-frame vector in the body frame."""
    n, e, d = v_ned
    return (r[0][0] * n + r[1][0] * e + r[2][0] * d,
            r[0][1] * n + r[1][1] * e + r[2][1] * d,
            r[0][2] * n + r[1][2] * e + r[2][2] * d)


def frd_to_ned(r: Rows, v_frd: tuple[float, float, float]) -> tuple[float, float, float]:
    """R_ned_frd @ v_frd: a body-frame vector in the earth frame."""
    x, y, z = v_frd
    return (r[0][0] * x + r[0][1] * y + r[0][2] * z,
            r[1][0] * x + r[1][1] * y + r[1][2] * z,
            r[2][0] * x + r[2][1] * y + r[2][2] * z)


def thrust_error_angle(roll_t: float, pitch_t: float, yaw_t: float, roll: float, pitch: float, yaw: float) -> float:
    """The angle [rad] between the target's thrust vector and the vehicle's (their body z axes):
    AC_AttitudeControl's get_att_error_angle_deg (``_thrust_error_angle``), in radians."""
    # (each body z axis in NED: cy sp cr + sy sr, sy sp cr - cy sr, cp cr; written out, the flight core compiles it)
    cr, sr, cp, sp = math.cos(roll_t), math.sin(roll_t), math.cos(pitch_t), math.sin(pitch_t)
    cy, sy = math.cos(yaw_t), math.sin(yaw_t)
    a0, a1, a2 = cy * sp * cr + sy * sr, sy * sp * cr - cy * sr, cp * cr
    cr, sr, cp, sp = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    b0, b1, b2 = cy * sp * cr + sy * sr, sy * sp * cr - cy * sr, cp * cr
    dot = a0 * b0 + a1 * b1 + a2 * b2
    return math.acos(max(-1.0, min(1.0, dot)))
