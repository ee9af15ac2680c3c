"""AC_WPNav's straight-line paths and the landing descent over the flight core's arrays: the reference moving
along a line (the square-root controller on the remaining distance, within the speed and acceleration
limits), and what a mode's task does at its turns while the flight core flies for it (``G_PATH``)."""

from __future__ import annotations

import math

from autopilot.core.autoyaw import auto_yaw
from autopilot.core.control_math import sqrt_controller, wrap_pi
from autopilot.core.layout import (
    AT_ANGLES,
    AT_CLIMB,
    AT_LEAN,
    AT_LEAN_T,
    AT_RATES,
    AT_ROTATING,
    E_X,
    E_Y,
    E_Z,
    G_ACCEL_FF,
    G_DESCENT_HIGH,
    G_DESCENT_HOME_D,
    G_DESCENT_LOW_ALT,
    G_DESCENT_SLOW,
    G_DT_MODE,
    G_MODE_DIV,
    G_PATH,
    G_PITCH_T,
    G_POS_T,
    G_ROI,
    G_ROLL_T,
    G_VEL_FF,
    G_YAW_GOAL,
    G_YAW_PROGRAM,
    G_YAW_RATE_FF,
    G_YAW_SLEW,
    G_YAW_T,
    PATH0,
    PATH_ATTITUDE,
    PATH_DESCENT,
    PATH_LINE,
    PATH_POSVEL,
    PATH_VEL,
    Q_A,
    Q_ACCEL,
    Q_ACCEL_MAX,
    Q_END,
    Q_END_SPEED,
    Q_JERK,
    Q_LENGTH,
    Q_P,
    Q_PAUSED,
    Q_POS,
    Q_S,
    Q_SPEED_MAX,
    Q_START,
    Q_UNIT,
    Q_V,
    Q_VEL,
    YAW_KEEP,
    Floats,
)

ARRIVED_M = 0.005          # the reference snaps to the end this close, once slow
ARRIVED_MPS = 0.01


def _path_set(q: Floats, b: int, s: float, v: float, a: float) -> None:
    """The reference at distance ``s`` along the line, speed ``v``, acceleration ``a``: its values and NED
    position, velocity and acceleration."""
    q[b + Q_V], q[b + Q_A], q[b + Q_S] = v, a, s
    for i in range(3):
        u = q[b + Q_UNIT + i]
        q[b + Q_ACCEL + i] = u * a
        q[b + Q_POS + i] = q[b + Q_START + i] + u * s
        q[b + Q_VEL + i] = u * v


def path_advance(q: Floats, b: int, dt: float) -> None:
    """StraightLinePath.advance of the path whose values start at ``q[b]`` (Q_*): the reference moves by
    ``dt`` -- its speed along the line ArduPilot's square-root controller on the remaining distance (or
    towards the end speed), within the speed limit; paused it slows to a stop -- and the position, velocity
    and acceleration it gives are written.  Without a jerk limit (``Q_JERK`` 0) it accelerates at most at
    the limit and brakes at twice it; with one it is AP_Math's shape_pos_vel_accel: the speed wanted from
    the remaining distance at half the gain ``Q_P`` and half the acceleration, the acceleration towards it
    by the square-root controller at ``Q_P`` within the limit, moving at most by the jerk limit."""
    length, end_speed = q[b + Q_LENGTH], q[b + Q_END_SPEED]
    v_old = q[b + Q_V]
    if path_arriving(q, b) and (abs(v_old) <= ARRIVED_MPS or end_speed > 0.0):    # arrived: at the end
        q[b + Q_S], q[b + Q_V], q[b + Q_A] = length, end_speed, 0.0
        for i in range(3):
            q[b + Q_POS + i] = q[b + Q_END + i]
            q[b + Q_VEL + i] = q[b + Q_UNIT + i] * end_speed
            q[b + Q_ACCEL + i] = 0.0
        return
    if q[b + Q_JERK] > 0.0:
        _path_advance_shaped(q, b, dt)
        return
    remaining = length - q[b + Q_S]
    a_max, speed_max = q[b + Q_ACCEL_MAX], q[b + Q_SPEED_MAX]
    paused = q[b + Q_PAUSED] != 0.0
    if paused:
        v_wanted = 0.0
    else:
        if end_speed > 0.0:
            w = math.sqrt(end_speed * end_speed + 2.0 * a_max * remaining)
        else:
            w = sqrt_controller(remaining, q[b + Q_P], a_max)
        v_wanted = w if w < speed_max else speed_max
    if v_old < v_wanted:
        x = v_old + a_max * dt
        v = x if x < v_wanted else v_wanted
    else:
        x = v_old - (a_max if paused else 2.0 * a_max) * dt
        v = x if x > v_wanted else v_wanted
    a = (v - v_old) / dt
    s = q[b + Q_S] + v * dt
    s = s if s < length else length
    _path_set(q, b, s, v, a)


def path_arriving(q: Floats, b: int) -> bool:
    """The reference of the path at ``q[b]`` is at its end or so close that an advance may snap it there:
    within ARRIVED_M of it -- a jerk-limited line stopping there (GUIDED's) on either side, as its
    reference overshoots the end and comes back (see _path_advance_shaped), and only once slow."""
    remaining = q[b + Q_LENGTH] - q[b + Q_S]
    if q[b + Q_JERK] > 0.0 and q[b + Q_END_SPEED] <= 0.0:
        return abs(remaining) <= ARRIVED_M and abs(q[b + Q_V]) <= ARRIVED_MPS
    return remaining <= ARRIVED_M


def _path_advance_shaped(q: Floats, b: int, dt: float) -> None:
    """path_advance with a jerk limit: ArduCopter's GUIDED position target, shaped by AC_PosControl::input_pos_xyz
    (AP_Math's shape_pos_vel_accel_xy with PSC_JERK_XY) rather than stepped.  Along the line the reference's
    speed wanted is the square-root controller on the signed distance left at half the gain ``Q_P`` (jerk over
    acceleration) and half the acceleration; its acceleration goes towards that speed by the square-root
    controller at ``Q_P`` within the limit and changes at most by the jerk limit; its position and speed are
    integrated (update_pos_vel_accel_xy).  With the speed loop twice as fast as the position loop the
    reference is damped at 1/sqrt(2): stopping at the end (``Q_END_SPEED`` 0) it passes the end by ~4 % of a
    short move and comes back, as ArduCopter's target does (logged PSCN/PSCE on ArduCopter 4.7 SITL: 1 m
    from a hover, 4.3 % past at 3.4 s).  Flown through (an end speed) it stops at the end."""
    length, end_speed = q[b + Q_LENGTH], q[b + Q_END_SPEED]
    remaining = length - q[b + Q_S]
    v_old, a_old = q[b + Q_V], q[b + Q_A]
    a_max, speed_max, k_v, jerk = q[b + Q_ACCEL_MAX], q[b + Q_SPEED_MAX], q[b + Q_P], q[b + Q_JERK]
    if q[b + Q_PAUSED] != 0.0:
        v_wanted = 0.0
    elif end_speed > 0.0:
        v_wanted = math.sqrt(end_speed * end_speed + a_max * max(remaining, 0.0))
    else:
        v_wanted = sqrt_controller(remaining, 0.5 * k_v, 0.5 * a_max)
    v_wanted = v_wanted if v_wanted < speed_max else speed_max
    v_wanted = v_wanted if v_wanted > -speed_max else -speed_max
    a_t = sqrt_controller(v_wanted - v_old, k_v, jerk)
    a_t = a_max if a_t > a_max else -a_max if a_t < -a_max else a_t
    step = jerk * dt
    da = a_t - a_old
    a = a_old + (step if da > step else -step if da < -step else da)
    v = v_old + a * dt
    s = q[b + Q_S] + v_old * dt + 0.5 * a * dt * dt
    if end_speed > 0.0 and s >= length:   # flown through: at the end, at the end speed
        s, v, a = length, end_speed, 0.0
    elif q[b + Q_PAUSED] != 0.0 and v * v_old <= 0.0:     # paused: stopped on the line
        v, a = 0.0, 0.0
    _path_set(q, b, s, v, a)


def track_advance(q: Floats, b: int, posvel: bool, dt: float) -> None:
    """GUIDED's moving targets by ``dt`` (:class:`autopilot.navigation.TargetTrack`, values from ``q[b]``):
    with ``posvel`` the position moving at the velocity (ArduCopter's PosVelAccel), else the velocity changing
    at the acceleration, if there is one (its VelAccel / Accel)."""
    if posvel:
        for i in range(3):
            q[b + Q_POS + i] = q[b + Q_POS + i] + q[b + Q_VEL + i] * dt
    elif q[b + Q_ACCEL] != 0.0 or q[b + Q_ACCEL + 1] != 0.0 or q[b + Q_ACCEL + 2] != 0.0:
        for i in range(3):
            q[b + Q_VEL + i] = q[b + Q_VEL + i] + q[b + Q_ACCEL + i] * dt


def attitude_advance(q: Floats, b: int, dt: float) -> None:
    """GUIDED's attitude target by ``dt`` (:class:`autopilot.navigation.AttitudeTarget`, values from ``q[b]``):
    the angles moved by the body rates, if given (as ArduCopter's body-rate input), and the roll and pitch
    targets within the lean limit."""
    if q[b + AT_ROTATING] != 0.0:
        q[b + AT_ANGLES] = q[b + AT_ANGLES] + q[b + AT_RATES] * dt
        q[b + AT_ANGLES + 1] = q[b + AT_ANGLES + 1] + q[b + AT_RATES + 1] * dt
        q[b + AT_ANGLES + 2] = wrap_pi(q[b + AT_ANGLES + 2] + q[b + AT_RATES + 2] * dt)
    lean = q[b + AT_LEAN]
    for i in range(2):
        x = q[b + AT_ANGLES + i]
        q[b + AT_LEAN_T + i] = -lean if x < -lean else lean if x > lean else x


def descent_speed(alt: float, high: float, low_alt: float, slow: float) -> float:
    """The landing descent's speed [m/s, down] at ``alt`` [m] above home: ``high`` above ``low_alt``, else
    ``slow`` (ArduCopter's land_run_vertical_control with LAND_SPEED_HIGH / LAND_ALT_LOW / LAND_SPEED)."""
    return high if alt > low_alt else slow


def mode_path(f: Floats, g: Floats, tick: int) -> None:
    """The mode task's turn in loop period ``tick`` while the flight core flies for the mode: what the mode's
    run would do -- along a straight line (``G_PATH``) :func:`path_advance`, the reference its position,
    velocity and (NE) acceleration targets; in a landing descent the altitude target where the vehicle is and
    the descent speed; GUIDED's moving targets (:func:`track_advance`) their position, velocity and
    acceleration, its attitude target (:func:`attitude_advance`) the lean, heading and climb -- for autopilot.control.Cascade.publish's targets, then its heading
    (``G_YAW_PROGRAM``: :func:`autopilot.core.autoyaw.auto_yaw`)."""
    if tick % int(g[G_MODE_DIV]) != 0:
        return
    kind = g[G_PATH]
    if kind == PATH_DESCENT:
        g[G_POS_T + 2] = f[E_Z]
        g[G_VEL_FF + 2] = descent_speed(g[G_DESCENT_HOME_D] - f[E_Z], g[G_DESCENT_HIGH], g[G_DESCENT_LOW_ALT],
                                        g[G_DESCENT_SLOW])
    elif kind == PATH_LINE:
        path_advance(f, PATH0, g[G_DT_MODE])
        for i in range(3):
            g[G_POS_T + i] = f[PATH0 + Q_POS + i]
            g[G_VEL_FF + i] = f[PATH0 + Q_VEL + i]
        g[G_ACCEL_FF], g[G_ACCEL_FF + 1] = f[PATH0 + Q_ACCEL], f[PATH0 + Q_ACCEL + 1]
    elif kind == PATH_POSVEL or kind == PATH_VEL:
        posvel = kind == PATH_POSVEL
        track_advance(f, PATH0, posvel, g[G_DT_MODE])
        for i in range(3):
            if posvel:
                g[G_POS_T + i] = f[PATH0 + Q_POS + i]
            g[G_VEL_FF + i] = f[PATH0 + Q_VEL + i]
        g[G_ACCEL_FF], g[G_ACCEL_FF + 1] = f[PATH0 + Q_ACCEL], f[PATH0 + Q_ACCEL + 1]
    elif kind == PATH_ATTITUDE:
        attitude_advance(f, PATH0, g[G_DT_MODE])
        g[G_ROLL_T], g[G_PITCH_T] = f[PATH0 + AT_LEAN_T], f[PATH0 + AT_LEAN_T + 1]
        g[G_YAW_T] = f[PATH0 + AT_ANGLES + 2]
        g[G_YAW_RATE_FF] = f[PATH0 + AT_RATES + 2] if f[PATH0 + AT_ROTATING] != 0.0 else 0.0
        g[G_VEL_FF], g[G_VEL_FF + 1], g[G_VEL_FF + 2] = 0.0, 0.0, -f[PATH0 + AT_CLIMB]
    if g[G_YAW_PROGRAM] != YAW_KEEP:
        g[G_YAW_T], g[G_YAW_RATE_FF] = auto_yaw(g[G_YAW_PROGRAM], g[G_YAW_GOAL], g[G_YAW_SLEW], g[G_ROI],
                                                g[G_ROI + 1], f[E_X], f[E_Y], g[G_VEL_FF], g[G_VEL_FF + 1],
                                                g[G_YAW_T], g[G_YAW_RATE_FF], g[G_DT_MODE])


def path_ended(f: Floats, g: Floats) -> bool:
    """The straight line the flight core flies (``G_PATH``) is at its end (or so close that the next
    advance snaps there): what follows is the mode's to decide, so a run of quiet periods stops.  (A descent
    ends at touchdown: the land detector's watch stops the run.)"""
    return g[G_PATH] == PATH_LINE and path_arriving(f, PATH0)


#: the functions of this module compiled into the flight core, callees before callers
COMPILED = (_path_set, path_arriving, _path_advance_shaped, path_advance, track_advance, attitude_advance, descent_speed, mode_path, path_ended)
