"""AP_MotorsMatrix over the flight core's arrays: the thrust curve and output_armed_stabilizing's mix --
roll and pitch first, yaw in the headroom left, the throttle moved as little as needed -- into rotor-speed
commands and actuator outputs (``f``'s ``O_*`` fields)."""

from __future__ import annotations

import math

from autopilot.core.layout import (
    G_EXPO,
    G_OMEGA_MAX,
    G_PITCH_F,
    G_ROLL_F,
    G_SPIN_MAX,
    G_SPIN_MIN,
    G_YAW_F,
    G_YAW_HEADROOM,
    O_ACT,
    O_LIMIT_RP,
    O_LIMIT_THRUST,
    O_LIMIT_YAW,
    O_ROTOR,
    Floats,
)


def thrust_curve(thrust: float, expo: float) -> float:
    """AP_MotorsMulticopter::apply_thrust_curve_and_volt_scaling (no voltage scaling): the throttle
    ratio that gives the thrust fraction ``thrust`` (0..1) of a motor whose thrust is
    ``(1 - expo) * r + expo * r^2`` of its range."""
    thrust = 0.0 if thrust < 0.0 else 1.0 if thrust > 1.0 else thrust
    if expo == 0.0:
        return thrust
    return ((expo - 1.0) + math.sqrt((1.0 - expo) * (1.0 - expo) + 4.0 * expo * thrust)) / (2.0 * expo)


def motor_pwm(pwm_min: float, pwm_max: float, actuator: float) -> float:
    """A motor's output [us] for its actuator output (0..1) between MOT_PWM_MIN and MOT_PWM_MAX, unrounded
    (AP_MotorsMulticopter::output_to_pwm: SERVO_OUTPUT_RAW, the RCOU record and the firmware's outputs)."""
    return pwm_min + (pwm_max - pwm_min) * actuator


def _actuator(g: Floats, thrust: float) -> float:
    """Motors.actuator: AP_MotorsMulticopter::thrust_to_actuator."""
    return g[G_SPIN_MIN] + (g[G_SPIN_MAX] - g[G_SPIN_MIN]) * thrust_curve(thrust, g[G_EXPO])


def mix(f: Floats, g: Floats, roll: float, pitch: float, yaw: float, throttle: float, throttle_avg_max: float) -> None:
    """Motors.output into ``f``'s output fields."""
    limit_thrust = 0.0
    if throttle <= 0.0:
        throttle, limit_thrust = 0.0, -1.0
    elif throttle >= 1.0:
        throttle, limit_thrust = 1.0, 1.0
    if throttle_avg_max < throttle:
        throttle_avg_max = throttle
    elif throttle_avg_max > 1.0:
        throttle_avg_max = 1.0
    best = 0.5 if throttle_avg_max > 0.5 else throttle_avg_max
    rp0 = roll * g[G_ROLL_F] + pitch * g[G_PITCH_F]
    rp1 = roll * g[G_ROLL_F + 1] + pitch * g[G_PITCH_F + 1]
    rp2 = roll * g[G_ROLL_F + 2] + pitch * g[G_PITCH_F + 2]
    rp3 = roll * g[G_ROLL_F + 3] + pitch * g[G_PITCH_F + 3]
    y0, y1, y2, y3 = g[G_YAW_F], g[G_YAW_F + 1], g[G_YAW_F + 2], g[G_YAW_F + 3]
    yaw_allowed = 1.0
    for i in range(4):
        rp = rp0 if i == 0 else rp1 if i == 1 else rp2 if i == 2 else rp3
        yf = g[G_YAW_F + i]
        if yf != 0.0:
            room = 1.0 - (best + rp) if yaw * yf > 0.0 else best + rp
            room = abs((room if room > 0.0 else 0.0) / yf)
            if room < yaw_allowed:
                yaw_allowed = room
    if yaw_allowed < g[G_YAW_HEADROOM]:
        yaw_allowed = g[G_YAW_HEADROOM]
    limit_yaw = 0.0
    if yaw > yaw_allowed:
        yaw, limit_yaw = yaw_allowed, 1.0
    elif yaw < -yaw_allowed:
        yaw, limit_yaw = -yaw_allowed, 1.0
    m0, m1, m2, m3 = rp0 + yaw * y0, rp1 + yaw * y1, rp2 + yaw * y2, rp3 + yaw * y3
    low = m0
    if m1 < low:
        low = m1
    if m2 < low:
        low = m2
    if m3 < low:
        low = m3
    high = m0
    if m1 > high:
        high = m1
    if m2 > high:
        high = m2
    if m3 > high:
        high = m3
    scale = 1.0
    if high - low > 1.0:
        scale = 1.0 / (high - low)
    if throttle_avg_max + low < 0.0:
        v = -throttle_avg_max / low
        if v < scale:
            scale = v
    high, low = high * scale, low * scale
    best = -low
    adjust = throttle - best
    limit_rp = 0.0
    if scale < 1.0:
        limit_rp = limit_yaw = 1.0
        if adjust > 0.0:
            limit_thrust = 1.0
        adjust = 0.0
    elif adjust < 0.0:
        adjust = 0.0
    elif adjust > 1.0 - (best + high):
        adjust = 1.0 - (best + high)
        limit_thrust = 1.0
    base = best + adjust
    a0, a1, a2, a3 = (_actuator(g, base + scale * m0), _actuator(g, base + scale * m1),
                      _actuator(g, base + scale * m2), _actuator(g, base + scale * m3))
    w = g[G_OMEGA_MAX]
    f[O_ROTOR], f[O_ROTOR + 1], f[O_ROTOR + 2], f[O_ROTOR + 3] = a0 * w, a1 * w, a2 * w, a3 * w
    f[O_ACT], f[O_ACT + 1], f[O_ACT + 2], f[O_ACT + 3] = a0, a1, a2, a3
    f[O_LIMIT_RP], f[O_LIMIT_YAW], f[O_LIMIT_THRUST] = limit_rp, limit_yaw, limit_thrust


#: the functions of this module compiled into the flight core, callees before callers
COMPILED = (thrust_curve, motor_pwm, _actuator, mix)
