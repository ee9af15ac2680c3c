"""ArduCopter's 10 Hz vehicle checks over the flight core's arrays: crash_check, the battery monitor and its
failsafe levels, the auto-disarm timer -- the arithmetic, whoever runs it.

The firmware's ``vehicle`` task (:class:`autopilot.copter.vehicle_checks.VehicleChecks`) calls these functions
in its rounds and acts on what they find (the texts, the disarm, the failsafe's mode change).  While the
firmware has nothing else to do at the task's turns, the flight core runs them itself in the quiet loop
periods (:func:`vehicle_task`): a turn that finds something to say or do is undone and left to the firmware,
so the flight is the same either way (``tests/test_wake.py``).  Their state is the ``CK0`` block of ``f``
(:data:`autopilot.core.layout.CHECKS`), their configuration the ``G_CK_*``, ``G_BATT_*`` ... fields of ``g``,
which the firmware writes before either runs them.
"""

from __future__ import annotations

import math

from autopilot.core.layout import (
    CHECKS_LEN,
    CK0,
    CK_ACCEL,
    CK_AIRBORNE,
    CK_BAT_A,
    CK_BAT_LEVEL,
    CK_BAT_MAH,
    CK_BAT_V,
    CK_BAT_WH,
    CK_BELOW,
    CK_CRASH_ACC,
    CK_CRASH_ERR,
    CK_CRASH_S,
    CK_DISARM_S,
    CK_KEEP,
    E_AX,
    E_AY,
    E_AZ,
    E_PITCH,
    E_ROLL,
    E_YAW,
    E_Z,
    EKF_TYPE_SIM,
    G_ARMED,
    G_BATT_CAP,
    G_BATT_CRT_MAH,
    G_BATT_CRT_V,
    G_BATT_LOW_MAH,
    G_BATT_LOW_V,
    G_BATT_TIMER,
    G_CK_DIV,
    G_CK_WATCH,
    G_CRASH_ON,
    G_DISARM_DELAY,
    G_DISARM_ON,
    G_DT_CK,
    G_EKF_THRESH,
    G_EKF_TYPE,
    G_EKF_WATCH,
    G_EV_SEEN,
    G_HOME_D,
    G_LANDED,
    H_PITCH_T,
    H_ROLL_T,
    K_AID,
    K_EV_ALIGNED,
    K_HGT_TIMEOUT,
    K_POS_TIMEOUT,
    K_SNS_BATTERY_A,
    K_SNS_BATTERY_V,
    K_STATE,
    K_TR_HGT,
    K_TR_MAG,
    K_TR_POS,
    K_TR_VEL,
    K_VEL_TIMEOUT,
    Floats,
)
from autopilot.core.pid import lowpass_alpha
from autopilot.rotation import thrust_error_angle

CRASH_CHECK_TRIGGER_S = 2.0
CRASH_CHECK_ANGLE_DEG = 30.0
CRASH_CHECK_ANGLE_RAD = math.radians(CRASH_CHECK_ANGLE_DEG)
CRASH_CHECK_ACCEL_MAX = 3.0            # [m/s^2]
CRASH_CHECK_AIRBORNE_M = 0.5           # the check starts once the vehicle has climbed this far above home
BATT_OK, BATT_LOW, BATT_CRITICAL = 0, 1, 2     # the battery failsafe's levels (AP_BattMonitor's)


def crash_check(f: Floats, g: Floats, dt: float) -> bool:
    """Copter::crash_check: armed, not landed, in a mode that checks, the 1 Hz filtered acceleration under
    3 m/s^2 and the attitude 30 degrees from its target for 2 s: True, crashed (the error angle [deg] and the
    acceleration in ``CK_CRASH_ERR``, ``CK_CRASH_ACC``, for the text)."""
    c = CK0
    alpha = lowpass_alpha(1.0, dt)
    ax = f[c + CK_ACCEL] + alpha * (f[E_AX] - f[c + CK_ACCEL])
    ay = f[c + CK_ACCEL + 1] + alpha * (f[E_AY] - f[c + CK_ACCEL + 1])
    az = f[c + CK_ACCEL + 2] + alpha * (f[E_AZ] - f[c + CK_ACCEL + 2])
    f[c + CK_ACCEL], f[c + CK_ACCEL + 1], f[c + CK_ACCEL + 2] = ax, ay, az
    armed, landed = g[G_ARMED] != 0.0, g[G_LANDED] != 0.0
    if armed and not landed and g[G_HOME_D] - f[E_Z] > CRASH_CHECK_AIRBORNE_M:
        f[c + CK_AIRBORNE] = 1.0
    elif not armed or landed:
        f[c + CK_AIRBORNE] = 0.0
    if f[c + CK_AIRBORNE] == 0.0 or g[G_CRASH_ON] == 0.0:
        # (ArduCopter's land_complete stays set until its takeoff is under way; this one's clears at the
        # takeoff command, so the check waits until the vehicle has left the ground)
        f[c + CK_CRASH_S] = 0.0
        return False
    accel = math.sqrt(ax ** 2 + ay ** 2 + az ** 2)
    if accel >= CRASH_CHECK_ACCEL_MAX:
        f[c + CK_CRASH_S] = 0.0
        return False
    # the lean's error: ArduCopter's attitude target turns towards a new heading at the slew rate, so its
    # error is the lean's; this controller's heading target is the mode's, reached the same way
    roll_t, pitch_t, roll, pitch = f[H_ROLL_T], f[H_PITCH_T], f[E_ROLL], f[E_PITCH]
    if abs(roll_t - roll) + abs(pitch_t - pitch) <= CRASH_CHECK_ANGLE_RAD:
        f[c + CK_CRASH_S] = 0.0                 # (the error is no more than that sum: no need to compute it)
        return False
    error = math.degrees(thrust_error_angle(roll_t, pitch_t, f[E_YAW], roll, pitch, f[E_YAW]))
    if error <= CRASH_CHECK_ANGLE_DEG:
        f[c + CK_CRASH_S] = 0.0
        return False
    f[c + CK_CRASH_S] += dt
    if f[c + CK_CRASH_S] >= CRASH_CHECK_TRIGGER_S:
        f[c + CK_CRASH_ERR], f[c + CK_CRASH_ACC] = error, accel
        f[c + CK_CRASH_S] = 0.0
        return True
    return False


def battery_read(f: Floats, dt: float) -> None:
    """AP_BattMonitor's analog backend: the voltage and current the firmware last read, the charge and energy
    used integrated over ``dt`` s."""
    c = CK0
    voltage, current = f[K_SNS_BATTERY_V], f[K_SNS_BATTERY_A]
    f[c + CK_BAT_V], f[c + CK_BAT_A] = voltage, current
    f[c + CK_BAT_MAH] += current * dt / 3.6
    f[c + CK_BAT_WH] += voltage * current * dt / 3600.0


def battery_levels(f: Floats, g: Floats, dt: float) -> int:
    """The battery failsafe's levels ``dt`` s after their last check: the voltage under BATT_LOW_VOLT /
    BATT_CRT_VOLT for BATT_LOW_TIMER, or the charge left under BATT_LOW_MAH / BATT_CRT_MAH.  Returns a level
    newly reached (BATT_LOW, BATT_CRITICAL; the level never goes back down while powered), else BATT_OK."""
    c = CK0
    voltage = f[c + CK_BAT_V]
    capacity = g[G_BATT_CAP]
    remaining_mah = capacity - f[c + CK_BAT_MAH]
    level = BATT_OK
    for lvl in (BATT_LOW, BATT_CRITICAL):
        volt = g[G_BATT_LOW_V] if lvl == BATT_LOW else g[G_BATT_CRT_V]
        mah = g[G_BATT_LOW_MAH] if lvl == BATT_LOW else g[G_BATT_CRT_MAH]
        below = c + CK_BELOW + lvl - 1
        if volt > 0.0 and voltage < volt:
            f[below] += dt
        else:
            f[below] = 0.0
        voltage_failed = volt > 0.0 and f[below] >= max(g[G_BATT_TIMER], dt)
        mah_failed = mah > 0.0 and capacity > 0.0 and remaining_mah < mah
        if voltage_failed or mah_failed:
            level = lvl
    if level > f[c + CK_BAT_LEVEL]:
        f[c + CK_BAT_LEVEL] = level
        return level
    return BATT_OK


def remaining_fraction(consumed_mah: float, capacity_mah: float) -> float:
    """The charge left of BATT_CAPACITY (1 without one), never below 0."""
    if capacity_mah <= 0.0:
        return 1.0
    left = 1.0 - consumed_mah / capacity_mah
    return left if left > 0.0 else 0.0


def battery_monitor(f: Floats, g: Floats, dt: float) -> int:
    """The battery monitor's turn: :func:`battery_read`, then :func:`battery_levels` (its answer)."""
    battery_read(f, dt)
    return battery_levels(f, g, dt)


def auto_disarm(f: Floats, g: Floats, dt: float) -> bool:
    """motors.cpp's auto_disarm_check: armed on the ground for DISARM_DELAY in a mode that disarms (True:
    disarm now)."""
    delay = g[G_DISARM_DELAY]
    if g[G_ARMED] != 0.0 and g[G_LANDED] != 0.0 and delay > 0.0 and g[G_DISARM_ON] != 0.0:
        f[CK0 + CK_DISARM_S] += dt
        return f[CK0 + CK_DISARM_S] >= delay
    f[CK0 + CK_DISARM_S] = 0.0
    return False


def ekf_over_threshold(thresh: float, vel: float, pos: float, mag: float) -> bool:
    """Copter::ekf_over_threshold: two of compass, velocity and position variances over FS_EKF_THRESH (the
    velocity over twice counts as two), or the position with one of them."""
    over = 1 if mag >= thresh else 0
    if vel >= 2.0 * thresh:
        over += 2
    elif vel >= thresh:
        over += 1
    return (pos >= thresh and over >= 1) or over >= 2


def filter_has_position(f: Floats) -> bool:
    """The navigation filter has an absolute horizontal position (aligned, aiding, its position not timed out:
    EKF3's pred_horiz_pos_abs and not const_pos_mode)."""
    return f[K_STATE] != 0.0 and f[K_AID] != 0.0 and f[K_POS_TIMEOUT] == 0.0


def root(x: float) -> float:
    """A variance from the filter's test ratio (its square root; none below zero)."""
    return math.sqrt(x) if x > 0.0 else 0.0


# EKF_STATUS_FLAGS (MAVLink), as AP_AHRS's get_filter_status reports them
EKF_ATTITUDE, EKF_VELOCITY_HORIZ, EKF_VELOCITY_VERT, EKF_POS_HORIZ_REL, EKF_POS_HORIZ_ABS = 1, 2, 4, 8, 16
EKF_POS_VERT_ABS, EKF_CONST_POS_MODE, EKF_PRED_POS_HORIZ_REL, EKF_PRED_POS_HORIZ_ABS = 32, 128, 256, 512
EKF_UNINITIALIZED = 1024
#: what the SIM backend (AHRS_EKF_TYPE 10) reports: converged, GPS in use, no terrain
SIM_FLAGS = (EKF_ATTITUDE | EKF_VELOCITY_HORIZ | EKF_VELOCITY_VERT | EKF_POS_HORIZ_REL | EKF_POS_HORIZ_ABS
             | EKF_POS_VERT_ABS | EKF_PRED_POS_HORIZ_REL | EKF_PRED_POS_HORIZ_ABS)


def ekf_flags(f: Floats, g: Floats) -> int:
    """EKF_STATUS_FLAGS of the filter's state (EKF3's getFilterStatus; the SIM backend's own)."""
    if g[G_EKF_TYPE] == EKF_TYPE_SIM:
        return SIM_FLAGS
    if f[K_STATE] == 0.0:
        return EKF_UNINITIALIZED
    pos_timeout, vel_timeout, hgt_timeout = f[K_POS_TIMEOUT], f[K_VEL_TIMEOUT], f[K_HGT_TIMEOUT]
    flags = EKF_ATTITUDE
    aiding = f[K_AID] != 0.0
    if aiding and not (pos_timeout != 0.0 and vel_timeout != 0.0):
        flags |= EKF_VELOCITY_HORIZ
    if hgt_timeout == 0.0:
        flags |= EKF_VELOCITY_VERT | EKF_POS_VERT_ABS
    if aiding and pos_timeout == 0.0:
        flags |= EKF_POS_HORIZ_REL | EKF_POS_HORIZ_ABS | EKF_PRED_POS_HORIZ_REL | EKF_PRED_POS_HORIZ_ABS
    if not aiding:
        flags |= EKF_CONST_POS_MODE
    return flags


def ekf_variances(f: Floats, g: Floats) -> tuple[float, float, float, float]:
    """Velocity, horizontal position, height and compass variances (the square roots of the innovation
    test ratios, as EKF3's getVariances; the SIM backend's none)."""
    if g[G_EKF_TYPE] == EKF_TYPE_SIM:
        return 0.0, 0.0, 0.0, 0.0
    return root(f[K_TR_VEL]), root(f[K_TR_POS]), root(f[K_TR_HGT]), root(f[K_TR_MAG])


def ekf_ready(f: Floats, g: Floats, valid: bool, delay_us: float, time_us: float) -> bool:
    """The estimate has started (``valid``: the firmware took one; the filter aligned, or the SIM backend)
    and SIM_EKF_DELAY (``delay_us``) has passed at ``time_us``: what the firmware's checks and its telemetry
    call the EKF ready."""
    return valid and (g[G_EKF_TYPE] == EKF_TYPE_SIM or f[K_STATE] != 0.0) and time_us >= delay_us


def vehicle_task(f: Floats, g: Floats) -> bool:
    """A turn of the vehicle task in a quiet loop period, if the firmware would find nothing to say or do in
    it: the filter's event counts those its messages were told for; ekf_check passing (when ``G_EKF_WATCH``:
    a failing check counts towards the failsafe); no crash; no new battery failsafe level; no auto-disarm.
    True: done (the state advanced as the firmware's task would have advanced it).  False: the turn is the
    firmware's -- the state as it was before it."""
    for i in range(4):
        if f[K_EV_ALIGNED + i] != g[G_EV_SEEN + i]:
            return False
    if g[G_EKF_WATCH] != 0.0:
        thresh = g[G_EKF_THRESH]
        if not filter_has_position(f) or ekf_over_threshold(thresh, root(f[K_TR_VEL]), root(f[K_TR_POS]),
                                                            root(f[K_TR_MAG])):
            return False
    for i in range(CHECKS_LEN):
        f[CK_KEEP + i] = f[CK0 + i]
    dt = g[G_DT_CK]
    if crash_check(f, g, dt) or battery_monitor(f, g, dt) != BATT_OK or auto_disarm(f, g, dt):
        for i in range(CHECKS_LEN):
            f[CK0 + i] = f[CK_KEEP + i]
        return False
    return True


def checks_due(f: Floats, g: Floats, tick: int) -> bool:
    """Loop period number ``tick`` is a turn of the vehicle task the flight core runs (``G_CK_WATCH``) and
    :func:`vehicle_task` leaves it to the firmware (its state then as it was)."""
    if g[G_CK_WATCH] == 0.0 or tick % int(g[G_CK_DIV]) != 0:
        return False
    return not vehicle_task(f, g)


#: the functions of this module compiled into the flight core, callees first
COMPILED = (crash_check, battery_read, battery_levels, remaining_fraction, battery_monitor, auto_disarm, ekf_over_threshold,
            filter_has_position, root, ekf_flags, ekf_variances, ekf_ready, vehicle_task,
            checks_due)
