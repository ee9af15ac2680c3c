"""AC_AttitudeControl over the flight core's arrays: the angle loop (the square-root controller on the
angle errors, the body-rate targets slewed at the axis acceleration limits; ACRO's body rates; AUTOTUNE's
twitches) and the rate loop (the rate PIDs, SYSTEMID's injections, the angle boost), whose output the motors
mix (:mod:`autopilot.core.motors`)."""

from __future__ import annotations

import math

from autopilot.core.control_math import limit, slew, sqrt_controller, wrap_pi
from autopilot.core.layout import (
    A_ACCEL_T,
    A_PID_PITCH,
    A_PID_ROLL,
    A_PID_YAW,
    A_RATE_T,
    E_CP,
    E_CR,
    E_P,
    E_PITCH,
    E_Q,
    E_R,
    E_ROLL,
    E_SP,
    E_SR,
    E_YAW,
    G_ACCEL_MAX,
    G_ANGLE_P,
    G_BOOST,
    G_COS_TILT_MIN,
    G_PID_PITCH,
    G_PID_ROLL,
    G_PID_YAW,
    G_RATE_FRD,
    G_RATE_MAX,
    G_SLEW_YAW,
    G_SYSID_MIX,
    G_SYSID_RATE,
    G_THRUST,
    G_TWITCH,
    G_TWITCH_AXIS,
    G_TWITCH_RATE,
    G_XY,
    G_YAW_RATE_FF,
    G_YAW_T,
    G_Z,
    H_PITCH_T,
    H_ROLL_T,
    HOVER,
    O_LIMIT_RP,
    O_LIMIT_YAW,
    O_THROTTLE,
    TWITCH_NONE,
    TWITCH_RATE,
    V_THROTTLE,
    XY_RATE,
    Z_THRUST,
    Floats,
)
from autopilot.core.motors import mix
from autopilot.core.pid import pid_update

# AC_ATTITUDE_ACCEL_RP_CONTROLLER_MIN/MAX_RADSS, _Y_: the square-root controller's acceleration bounds [rad/s^2]
ACCEL_RP_MIN, ACCEL_RP_MAX = math.radians(40.0), math.radians(720.0)
ACCEL_Y_MIN, ACCEL_Y_MAX = math.radians(10.0), math.radians(120.0)
THR_MIX_MAX = 0.5                # ArduCopter's ATC_THR_MIX_MAX (autopilot.control's)


def _euler_rate_target(f: Floats, g: Floats, roll_rate: float, pitch_rate: float, yaw_rate: float, dt: float) -> None:
    """AttitudeController.set_euler_rate_target."""
    cr, sr, cp, sp = f[E_CR], f[E_SR], f[E_CP], f[E_SP]
    p_want = roll_rate - sp * yaw_rate
    q_want = cr * pitch_rate + sr * cp * yaw_rate
    r_want = -sr * pitch_rate + cr * cp * yaw_rate
    f[A_RATE_T] = slew(p_want, f[A_RATE_T], g[G_ACCEL_MAX] * dt)
    f[A_RATE_T + 1] = slew(q_want, f[A_RATE_T + 1], g[G_ACCEL_MAX + 1] * dt)
    f[A_RATE_T + 2] = slew(r_want, f[A_RATE_T + 2], g[G_ACCEL_MAX + 2] * dt)


def _angle_rate(error: float, p: float, accel_max: float, accel_min_limit: float, accel_max_limit: float,
                twitch: float, dt: float) -> float:
    """AC_AttitudeControl::update_ang_vel_target_from_att_error, one axis: the angle error [rad] to a rate
    [rad/s] through the square-root controller at half the axis's acceleration limit (within ArduCopter's
    bounds), no faster than closing the error in one period; P alone in a twitch (use_sqrt_controller(false))
    or with no acceleration limit."""
    if twitch != TWITCH_NONE or accel_max <= 0.0:
        return p * error
    accel = accel_max * 0.5
    accel = accel_min_limit if accel < accel_min_limit else accel_max_limit if accel > accel_max_limit else accel
    rate = sqrt_controller(error, p, accel)
    step = abs(error) / dt if dt > 0.0 else math.inf
    return step if rate > step else -step if rate < -step else rate


def attitude(f: Floats, g: Floats, dt: float) -> None:
    """Cascade.attitude_task: AttitudeController.update_angle, or set_body_rate_target in ACRO; AUTOTUNE's
    twitches (G_TWITCH)."""
    if g[G_XY] == XY_RATE:
        for i in range(3):
            f[A_RATE_T + i] = slew(limit(g[G_RATE_FRD + i], g[G_RATE_MAX + i]), f[A_RATE_T + i],
                                    g[G_ACCEL_MAX + i] * dt)
        return
    twitch = g[G_TWITCH]
    roll_rate = limit(_angle_rate(f[H_ROLL_T] - f[E_ROLL], g[G_ANGLE_P], g[G_ACCEL_MAX], ACCEL_RP_MIN, ACCEL_RP_MAX,
                                   twitch, dt), g[G_RATE_MAX])
    pitch_rate = limit(_angle_rate(f[H_PITCH_T] - f[E_PITCH], g[G_ANGLE_P + 1], g[G_ACCEL_MAX + 1], ACCEL_RP_MIN,
                                    ACCEL_RP_MAX, twitch, dt), g[G_RATE_MAX + 1])
    yaw_rate = limit(limit(_angle_rate(wrap_pi(g[G_YAW_T] - f[E_YAW]), g[G_ANGLE_P + 2], g[G_ACCEL_MAX + 2],
                                         ACCEL_Y_MIN, ACCEL_Y_MAX, twitch, dt), g[G_SLEW_YAW]) + g[G_YAW_RATE_FF],
                      g[G_RATE_MAX + 2])
    if twitch == TWITCH_NONE:
        _euler_rate_target(f, g, roll_rate, pitch_rate, yaw_rate, dt)
        return
    if twitch == TWITCH_RATE:        # input_rate_step_bf_roll_pitch_yaw: the axis stepped, the others held at rest
        f[A_RATE_T], f[A_RATE_T + 1], f[A_RATE_T + 2] = 0.0, 0.0, 0.0
        f[A_RATE_T + int(g[G_TWITCH_AXIS])] = g[G_TWITCH_RATE]
        return
    _euler_rate_target(f, g, roll_rate, pitch_rate, yaw_rate, 0.0)    # (no slew: the angle step's P alone)


def rate(f: Floats, g: Floats, dt: float) -> None:
    """Cascade.rate: the rate PIDs (AttitudeController.update_rate), SYSTEMID's injections, the angle boost,
    the mixer."""
    limit_rp = f[O_LIMIT_RP] != 0.0
    limit_yaw = f[O_LIMIT_YAW] != 0.0 or limit_rp
    pt, qt, rt = f[A_RATE_T], f[A_RATE_T + 1], f[A_RATE_T + 2]
    sp, sq, sr = g[G_SYSID_RATE], g[G_SYSID_RATE + 1], g[G_SYSID_RATE + 2]
    if sp != 0.0 or sq != 0.0 or sr != 0.0:
        pt, qt, rt = pt + sp, qt + sq, rt + sr
    roll = pid_update(f, A_PID_ROLL, g, G_PID_ROLL, pt, f[E_P], dt, limit_rp, True)
    pitch = pid_update(f, A_PID_PITCH, g, G_PID_PITCH, qt, f[E_Q], dt, limit_rp, True)
    yaw = pid_update(f, A_PID_YAW, g, G_PID_YAW, rt, f[E_R], dt, limit_yaw, True)
    f[A_ACCEL_T], f[A_ACCEL_T + 1], f[A_ACCEL_T + 2] = roll, pitch, yaw
    mr, mp, my = g[G_SYSID_MIX], g[G_SYSID_MIX + 1], g[G_SYSID_MIX + 2]
    if mr != 0.0 or mp != 0.0 or my != 0.0:
        roll, pitch, yaw = roll + mr, pitch + mp, yaw + my
    tilt = 1.0
    if g[G_BOOST] != 0.0:
        tilt = g[G_COS_TILT_MIN]
        c = f[E_CR] * f[E_CP]
        if c > tilt:
            tilt = c
    throttle_in = g[G_THRUST] if g[G_Z] == Z_THRUST else f[V_THROTTLE]
    throttle = (throttle_in if throttle_in > 0.0 else 0.0) / tilt
    f[O_THROTTLE] = throttle
    avg = throttle * (1.0 - THR_MIX_MAX) + f[HOVER] * THR_MIX_MAX
    mix(f, g, roll, pitch, yaw, throttle, avg if avg > throttle else throttle)


#: the functions of this module compiled into the flight core, callees before callers
COMPILED = (_euler_rate_target, _angle_rate, attitude, rate)
