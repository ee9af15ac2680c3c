"""MAV_CMD_DO_MOTOR_TEST: spin one motor at a throttle for a time (ArduCopter's motor_test.cpp).

Started only landed ("Motor Test: vehicle not landed"); "starting motor test", then the motor in test
order ``seq`` (1 = front right, then clockwise: AP_MotorsMatrix's test order) is driven at the throttle
(type 0 percent of MOT_PWM_MIN..MAX, 1 PWM, 2 the pilot's throttle channel, 3 as 0) while the others stay
stopped, for the timeout (at most 600 s); with a count above 1, half the timeout at minimum, then the
next motor.  A PWM outside 800..2200 or an unknown type stops the test; "finished motor test" at the end.
While it runs the motors are armed (the HEARTBEAT says so), as ArduCopter's ``motors->armed(true)``.
"""

from __future__ import annotations

from typing import Protocol

from autopilot.params import ParameterRegistry
from autopilot.rc import RCInput, mapped_channel
from autopilot.severity import SEV_CRITICAL, SEV_INFO


class TestedVehicle(Protocol):
    """What a motor test reads of the vehicle."""

    land_complete: bool

    @property
    def time_us(self) -> int: ...
    @property
    def params(self) -> ParameterRegistry: ...
    @property
    def rc(self) -> RCInput: ...

    def statustext(self, severity: int, text: str) -> None: ...

PWM_MIN, PWM_MAX = 800, 2200               # MOTOR_TEST_PWM_MIN / _MAX
TIMEOUT_MAX_S = 600                         # MOTOR_TEST_TIMEOUT_SEC
PERCENT, PWM, PILOT, COMPASS_CAL = 0, 1, 2, 3
#: test order (1..4) -> motor output index, per frame (AP_MotorsMatrix's quad X and plus)
TEST_ORDER = {"x": {1: 0, 2: 3, 3: 1, 4: 2}, "plus": {1: 0, 2: 1, 3: 2, 4: 3}}


class MotorTest:
    def __init__(self) -> None:
        self.active = False
        self.start_us = 0
        self.timeout_us = 0
        self.seq = 0
        self.count = 0
        self.kind = PERCENT
        self.value = 0

    def start(self, fw: TestedVehicle, seq: int, kind: int, value: int, timeout_s: float, count: int) -> bool:
        """Copter::mavlink_motor_test_start: True (ACCEPTED) or False (FAILED, said why)."""
        count = count or 1
        if not self.active:
            fw.statustext(SEV_INFO, "starting motor test")
            if not fw.land_complete:
                fw.statustext(SEV_CRITICAL, "Motor Test: vehicle not landed")
                return False
            self.active = True
        self.start_us = fw.time_us
        self.timeout_us = int(min(timeout_s, TIMEOUT_MAX_S) * 1e6)
        self.seq, self.count, self.kind, self.value = seq, count, kind, value
        return True

    def stop(self, fw: TestedVehicle) -> None:
        if self.active:
            self.active = False
            fw.statustext(SEV_INFO, "finished motor test")

    def output(self, fw: TestedVehicle) -> list[int] | None:
        """Copter::motor_test_output, every loop: the PWM per motor (None: the test is over)."""
        p = fw.params
        lo, hi = int(p["MOT_PWM_MIN"]), int(p["MOT_PWM_MAX"])
        out = [lo] * 4
        now = fw.time_us
        if now - self.start_us >= self.timeout_us:
            if self.count > 1:
                if now - self.start_us < self.timeout_us * 1.5:
                    return out                  # at minimum for half the test time
                self.seq += 1
                self.count -= 1
                self.start_us = now
                return out
            self.stop(fw)
            return None
        pwm = 0
        if self.kind in (PERCENT, COMPASS_CAL):
            if self.value <= 100:
                pwm = int(lo + (hi - lo) * self.value / 100.0)
        elif self.kind == PWM:
            pwm = self.value
        elif self.kind == PILOT:
            pwm = fw.rc.channel_pwm(p, mapped_channel(p, "throttle"))
        else:
            self.stop(fw)
            return None
        if not PWM_MIN <= pwm <= PWM_MAX:
            self.stop(fw)
            return None
        geometry = "x" if p["FRAME_TYPE"] == 1 else "plus"
        index = TEST_ORDER[geometry].get(self.seq)
        if index is not None:
            out[index] = pwm
        return out
