"""ArduCopter's AutoYaw (autoyaw.cpp) over plain numbers: the heading target of an autonomous mode at its task's
turn -- the one arithmetic the modes' Python runs and the flight core's mode path both call."""

from __future__ import annotations

import math

from autopilot.core.control_math import wrap_pi
from autopilot.core.layout import YAW_FACE, YAW_FIXED, YAW_RATE, YAW_ROI


def auto_yaw(kind: float, goal: float, rate: float, roi_n: float, roi_e: float, x: float, y: float, vel_n: float,
             vel_e: float, yaw: float, yaw_rate: float, dt: float) -> tuple[float, float]:
    """The heading target and its rate [rad, rad/s] after a turn of ``dt`` from ``yaw``, ``yaw_rate``:
    YAW_FIXED -- ``goal``, turned to at ``rate`` [rad/s] if above 0; YAW_RATE -- turning at ``rate``;
    YAW_FACE -- the direction of the velocity target (``vel_n``, ``vel_e``) once faster than 1 m/s;
    YAW_ROI -- towards ``roi_n``, ``roi_e`` from the vehicle at ``x``, ``y`` (right above it, as it was);
    else as it was."""
    if kind == YAW_FIXED:
        if rate > 0.0:
            err = wrap_pi(goal - yaw)
            step = rate * dt
            err = err if err < step else step
            return wrap_pi(yaw + (err if err > -step else -step)), 0.0
        return goal, 0.0
    if kind == YAW_RATE:
        return wrap_pi(yaw + rate * dt), rate
    if kind == YAW_FACE:
        if math.sqrt(vel_n * vel_n + vel_e * vel_e) > 1.0:
            yaw = math.atan2(vel_e, vel_n)
        return yaw, 0.0
    if kind == YAW_ROI:
        dn, de = roi_n - x, roi_e - y
        if math.sqrt(dn * dn + de * de) > 1.0:          # right above it the bearing means nothing: keep it
            yaw = math.atan2(de, dn)
        return yaw, 0.0
    return yaw, yaw_rate


#: the functions of this module compiled into the flight core
COMPILED = (auto_yaw,)
