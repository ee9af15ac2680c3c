"""FLIP (14): a 360 degree roll, then back to the mode it came from (ArduCopter's ModeFlip, mode_flip.cpp).

Entered from STABILIZE, ACRO or ALT_HOLD only, armed and flying, with the
throttle up in STABILIZE and ACRO and the roll stick within 40 degrees'
worth; the roll stick chooses the direction (right, or left with the stick
left).  ArduCopter pitch-flips with the pitch stick past 300/4500: the model's
Euler-angle kinematics are singular at 90 degrees of pitch, so that is refused
here (a departure listed in the README's compatibility table).  Start: 400 deg/s with the
throttle +0.2 until 45 degrees; Roll: 400 deg/s with the
throttle -0.24 until past inverted; Recover: back to the attitude at entry with
the throttle +0.2, done within 5 degrees of it.  Abandoned (back to the
original mode) after 2.5 s, on disarm or with a stick past 40 degrees' worth.
The pilot's throttle goes out without angle boost.
"""

from __future__ import annotations

import math

from autopilot.control import XY, Z
from autopilot.modes.base import Mode, ModeVehicle
from autopilot.modes.numbers import ModeNumber, ModeReason
from autopilot.modes.stick import pilot_throttle
from autopilot.severity import SEV_WARNING

THR_INC, THR_DEC = 0.20, 0.24                # FLIP_THR_INC, FLIP_THR_DEC


ROTATION_RATE = math.radians(400.0)          # FLIP_ROTATION_RATE


TIMEOUT_US = 2_500_000                       # FLIP_TIMEOUT_MS


RECOVERY_ANGLE = math.radians(5.0)           # FLIP_RECOVERY_ANGLE
STICK_40_DEG = 4000 / 4500                   # a stick past this is a pilot taking over (control_in 4000 of 4500)


STICK_DIRECTION = 300 / 4500
START, ROLL, RECOVER = "start", "roll", "recover"


class Flip(Mode):
    number = ModeNumber.FLIP
    crash_check_enabled = False   # (ArduCopter's mode_flip.cpp)
    requires_position = False

    def enter(self, fw: ModeVehicle) -> str | None:
        p = fw.params
        failed = ""                         # a silent init failure: "Mode change to FLIP failed: init failed"
        if not fw.mode.allows_flip:
            return failed
        if fw.mode.number in (0, 1) and not fw.rc.throttle_raised(p):
            return failed
        if abs(fw.rc.stick(p, "roll")) >= STICK_40_DEG:
            return failed
        if not fw.armed or fw.land_complete:
            return failed
        self.original = fw.mode.number
        self.state = START
        self.start_us = fw.time_us
        pitch_in, roll_in = fw.rc.stick(p, "pitch"), fw.rc.stick(p, "roll")
        if abs(pitch_in) > STICK_DIRECTION:
            # ArduCopter would pitch-flip; the model's Euler-angle kinematics (the paper's (2)) are singular at
            # 90 deg of pitch, so this emulator cannot fly one: refused, and said so (compatibility table)
            fw.statustext(SEV_WARNING, "Flip: pitch flips cannot be simulated (Euler model); roll flips only")
            return failed
        self.roll_dir = 1 if roll_in >= 0.0 else -1
        lean = math.radians(p.scaled("ANGLE_MAX"))
        e = fw.est
        self.attitude = (max(-lean, min(lean, e.roll)), max(-lean, min(lean, e.pitch)), e.yaw)
        return None

    def _back(self, fw: ModeVehicle) -> None:
        ok, _ = fw.set_mode(self.original, ModeReason.FLIP_COMPLETE)
        if not ok:
            fw.set_mode(ModeNumber.STABILIZE, ModeReason.FLIP_COMPLETE)

    def run(self, fw: ModeVehicle, dt: float) -> None:
        p, e, t = fw.params, fw.est, fw.targets
        if (not fw.armed or abs(fw.rc.stick(p, "roll")) >= STICK_40_DEG or abs(fw.rc.stick(p, "pitch")) >= STICK_40_DEG
                or fw.time_us - self.start_us > TIMEOUT_US):
            self._back(fw)                      # Abandon
            return
        throttle = pilot_throttle(fw, fw.cascade.throttle_hover)
        angle = e.roll * self.roll_dir
        rate = (ROTATION_RATE * self.roll_dir, 0.0, 0.0)
        t.xy = XY.RATE
        if self.state == START:
            throttle += THR_INC
            if angle >= math.radians(45.0):
                self.state = ROLL
        elif self.state == ROLL:
            throttle = max(throttle - THR_DEC, 0.0)
            if math.radians(-90.0) < angle < math.radians(45.0):
                self.state = RECOVER
        if self.state == RECOVER:
            t.xy = XY.ANGLE
            t.roll, t.pitch, t.yaw = self.attitude
            t.yaw_rate = 0.0
            throttle += THR_INC
            if abs(self.attitude[0] - e.roll) <= RECOVERY_ANGLE:
                self._back(fw)
        t.rate_frd = rate
        t.z, t.thrust, t.boost = Z.THRUST, throttle, False
