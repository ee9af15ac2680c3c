"""ArduCopter's mode numbers (the heartbeat's custom_mode, FLTMODEn, DO_SET_MODE): ArduCopter's ``Mode::Number``."""

from __future__ import annotations

from enum import IntEnum


class ModeNumber(IntEnum):
    STABILIZE = 0
    ACRO = 1
    ALT_HOLD = 2
    AUTO = 3
    GUIDED = 4
    LOITER = 5
    RTL = 6
    CIRCLE = 7
    LAND = 9
    DRIFT = 11
    SPORT = 13
    FLIP = 14
    AUTOTUNE = 15
    POSHOLD = 16
    BRAKE = 17
    THROW = 18
    AVOID_ADSB = 19
    GUIDED_NOGPS = 20
    SMART_RTL = 21
    FLOWHOLD = 22
    FOLLOW = 23
    ZIGZAG = 24
    SYSTEMID = 25
    AUTOROTATE = 26
    AUTO_RTL = 27
    TURTLE = 28


#: every mode number ArduCopter has, with its name (those not flown here are refused as ArduCopter refuses
#: a mode it was built without)
ARDUCOPTER_MODES: dict[int, str] = {int(m): m.name for m in ModeNumber}


class ModeReason(IntEnum):
    """Why the mode changed (ArduPilot's ModeReason, the MODE log record's Rsn): the ones set here."""

    UNKNOWN = 0
    RC_COMMAND = 1
    GCS_COMMAND = 2
    RADIO_FAILSAFE = 3
    BATTERY_FAILSAFE = 4
    EKF_FAILSAFE = 6
    FENCE_BREACHED = 10
    FLIP_COMPLETE = 13
    AVOIDANCE = 14
    AVOIDANCE_RECOVERY = 15
    THROW_COMPLETE = 16
