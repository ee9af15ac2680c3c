"""AC_PosControl over the flight core's arrays: the horizontal loop (position error -> velocity -> the velocity
PIDs -> acceleration within the lean limit -> lean angles) and the vertical loop (altitude -> climb rate ->
acceleration -> throttle), with AP_MotorsMulticopter's hover-throttle learning; ArduCopter works in cm."""

from __future__ import annotations

import math

from autopilot.core.layout import (
    E_AZ,
    E_CY,
    E_PITCH,
    E_ROLL,
    E_SY,
    E_VX,
    E_VY,
    E_VZ,
    E_X,
    E_Y,
    E_Z,
    G_ACC_FILTER,
    G_ACCEL_FF,
    G_HOVER_LEARN,
    G_HPID,
    G_HPOS_P,
    G_LEAN_MAX,
    G_PITCH_T,
    G_POS_T,
    G_ROLL_T,
    G_SPEED_DN,
    G_SPEED_MAX,
    G_SPEED_UP,
    G_VEL_FF,
    G_VPID_ACC,
    G_VPID_VEL,
    G_VPOS_P,
    G_XY,
    G_Z,
    GRAVITY,
    H_ACCEL_T,
    H_LIMITED,
    H_PID_E,
    H_PID_N,
    H_PITCH_T,
    H_ROLL_T,
    H_VEL_T,
    HOVER,
    O_LIMIT_THRUST,
    O_THROTTLE,
    V_ACCEL_MEAS,
    V_ACCEL_T,
    V_PID_ACC,
    V_PID_VEL,
    V_THROTTLE,
    V_VEL_T,
    XY_ANGLE,
    XY_RATE,
    XY_VEL,
    Z_THRUST,
    Z_VEL,
    Floats,
)
from autopilot.core.pid import lowpass_alpha, pid_reset, pid_update

CM = 100.0                       # ArduCopter's position controller works in cm
HOVER_TC_S = 10.0                # AP_MOTORS_THST_HOVER_TC: time constant of the hover-throttle learning
HOVER_MIN, HOVER_MAX = 0.125, 0.6875     # AP_MOTORS_THST_HOVER_MIN / _MAX
HOVER_LEVEL_RAD = math.radians(5.0)      # update_throttle_hover learns only within 5 deg of level


def position_xy(f: Floats, g: Floats, dt: float) -> None:
    """Cascade.position_xy: HorizontalController.update -- position error -> velocity target (P, capped at
    WPNAV_SPEED) -> velocity PIDs -> NE acceleration within the lean limit -> lean angles in the heading
    frame (ArduPilot's accel_to_lean_angles); in XY_ANGLE the mode's lean angles, in XY_RATE none."""
    mode = g[G_XY]
    if mode == XY_RATE or mode == XY_ANGLE:
        if mode == XY_ANGLE:
            f[H_ROLL_T], f[H_PITCH_T] = g[G_ROLL_T], g[G_PITCH_T]
        f[H_VEL_T], f[H_VEL_T + 1] = f[E_VX], f[E_VY]
        return
    ffn, ffe = g[G_VEL_FF], g[G_VEL_FF + 1]
    if mode == XY_VEL:
        vn, ve = ffn, ffe
    else:
        p = g[G_HPOS_P]
        vn = p * (g[G_POS_T] - f[E_X]) + ffn
        ve = p * (g[G_POS_T + 1] - f[E_Y]) + ffe
        # position control: capped at WPNAV_SPEED, or above a faster path (DO_CHANGE_SPEED)
        cap = 1.5 * math.sqrt(ffn * ffn + ffe * ffe)     # (not hypot: numba's differs from CPython's in the last bit)
        if not cap > g[G_SPEED_MAX]:
            cap = g[G_SPEED_MAX]
        speed = math.sqrt(vn * vn + ve * ve)
        if speed > cap > 0.0:
            vn, ve = vn * cap / speed, ve * cap / speed
    f[H_VEL_T], f[H_VEL_T + 1] = vn, ve
    limited = f[H_LIMITED] != 0.0
    an = pid_update(f, H_PID_N, g, G_HPID, vn * CM, f[E_VX] * CM, dt, limited, False) / CM + g[G_ACCEL_FF]
    ae = pid_update(f, H_PID_E, g, G_HPID, ve * CM, f[E_VY] * CM, dt, limited, False) / CM + g[G_ACCEL_FF + 1]
    accel_max = GRAVITY * math.tan(g[G_LEAN_MAX])
    accel = math.sqrt(an * an + ae * ae)
    if accel > accel_max:
        f[H_LIMITED] = 1.0
        an, ae = an * accel_max / accel, ae * accel_max / accel
    else:
        f[H_LIMITED] = 0.0
    f[H_ACCEL_T], f[H_ACCEL_T + 1] = an, ae
    cy, sy = f[E_CY], f[E_SY]
    a_fwd = cy * an + sy * ae
    a_right = -sy * an + cy * ae
    pitch = math.atan(-a_fwd / GRAVITY)
    f[H_PITCH_T] = pitch
    f[H_ROLL_T] = math.atan(a_right * math.cos(pitch) / GRAVITY)


def vertical_reset(f: Floats, accel_meas: float) -> None:
    """VerticalController.reset: the PIDs forgotten, the measured acceleration taken, no throttle."""
    pid_reset(f, V_PID_VEL)
    pid_reset(f, V_PID_ACC)
    f[V_ACCEL_MEAS] = accel_meas
    f[V_THROTTLE] = 0.0


def altitude(f: Floats, g: Floats, dt: float) -> None:
    """Cascade.altitude and Firmware._learn_hover: VerticalController.update -- altitude error -> climb
    rate (P, within WPNAV_SPEED_UP/DN) -> velocity PID -> acceleration target -> acceleration PID on the
    filtered measured acceleration -> throttle = hover + 0.001 PID (AC_PosControl::update_z_controller, in
    cm), then AP_MotorsMulticopter::update_throttle_hover in a steady level hover."""
    mode = g[G_Z]
    if mode == Z_THRUST:
        vertical_reset(f, f[E_AZ])
        return
    vz_ff = g[G_VEL_FF + 2]
    vz = vz_ff if mode == Z_VEL else g[G_VPOS_P] * (g[G_POS_T + 2] - f[E_Z]) + vz_ff
    v = vz if vz < g[G_SPEED_DN] else g[G_SPEED_DN]
    vz = v if v > -g[G_SPEED_UP] else -g[G_SPEED_UP]
    f[V_VEL_T] = vz
    limited = f[O_LIMIT_THRUST] != 0.0
    az_t = -pid_update(f, V_PID_VEL, g, G_VPID_VEL, -vz * CM, -f[E_VZ] * CM, dt, limited, False) / CM
    f[V_ACCEL_T] = az_t
    f[V_ACCEL_MEAS] += lowpass_alpha(g[G_ACC_FILTER], dt) * (f[E_AZ] - f[V_ACCEL_MEAS])
    f[V_THROTTLE] = f[HOVER] + 0.001 * pid_update(f, V_PID_ACC, g, G_VPID_ACC, -az_t * CM, -f[V_ACCEL_MEAS] * CM,
                                                  dt, limited, False)
    if (g[G_HOVER_LEARN] == 0.0 or vz_ff != 0.0 or abs(f[E_VZ]) >= 0.6 or abs(f[E_ROLL]) >= HOVER_LEVEL_RAD
            or abs(f[E_PITCH]) >= HOVER_LEVEL_RAD or f[O_THROTTLE] <= 0.0):
        return
    hover = f[HOVER]
    h = hover + dt / (dt + HOVER_TC_S) * (f[O_THROTTLE] - hover)
    h = h if h > HOVER_MIN else HOVER_MIN
    f[HOVER] = h if h < HOVER_MAX else HOVER_MAX


#: the functions of this module compiled into the flight core, callees before callers
COMPILED = (position_xy, vertical_reset, altitude)
