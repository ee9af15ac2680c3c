"""SYSTEMID (25): a chirp on one axis while the pilot flies as in STABILIZE (ArduCopter's mode_systemid.cpp
with AP_Math's Chirp, axes 1-13).

Entry needs SID_AXIS set ("No axis selected, SID_AXIS = 0") and, armed on the ground, a manual-throttle
mode to come from.  After 1 s the chirp starts: two cycles at SID_F_START_HZ, then a logarithmic sweep to
SID_F_STOP_HZ over SID_T_REC, faded in over SID_T_FADE_IN and out over SID_T_FADE_OUT, SID_MAGNITUDE
high.  It is added to the pilot's lean angle or yaw rate (axes 1-6; 4-6 are ArduCopter's "recovery" axes,
which differ only by switching off the body-frame feed-forward: the same here), to the body-rate target
(7-9), to the rate loops' normalised outputs (10-12) or to the throttle (13).  It stops when done
("SystemID Finished"), on landing, or past ANGLE_MAX; the pilot flies on.  SIDS (the set-up) and SIDD
(time, chirp, frequency, gyro [deg/s], accelerometer [m/s^2]) with ATT at 100 Hz go to the onboard log.
"""

from __future__ import annotations

import math

from autopilot.modes.base import ModeVehicle
from autopilot.modes.numbers import ModeNumber
from autopilot.modes.stabilize import Stabilize
from autopilot.modes.stick import pilot_lean, pilot_throttle, pilot_yaw_rate
from autopilot.severity import SEV_INFO

DELAY_S = 1.0                   # SYSTEM_ID_DELAY: the chirp starts this long after entry
NONE, INPUT_ROLL, INPUT_PITCH, INPUT_YAW, RECOVER_ROLL, RECOVER_PITCH, RECOVER_YAW = range(7)
RATE_ROLL, RATE_PITCH, RATE_YAW, MIX_ROLL, MIX_PITCH, MIX_YAW, MIX_THROTTLE = range(7, 14)
TESTING, STOPPED = "testing", "stopped"


def chirp(t: float, magnitude: float, f_start: float, f_stop: float, fade_in: float, fade_out: float,
          const_freq: float, record: float) -> tuple[float, float]:
    """AP_Math's Chirp::update: (output, frequency [rad/s]) at ``t`` seconds into the test."""
    w_min, w_max = 2.0 * math.pi * f_start, 2.0 * math.pi * f_stop
    b = math.log(w_max / w_min)
    if t <= 0.0:
        window = 0.0
    elif t <= fade_in:
        window = 0.5 - 0.5 * math.cos(math.pi * t / fade_in)
    elif t <= record - fade_out:
        window = 1.0
    elif t <= record:
        window = 0.5 - 0.5 * math.cos(math.pi * (t - (record - fade_out)) / fade_out + math.pi)
    else:
        window = 0.0
    if t <= 0.0:
        return 0.0, w_min
    if t <= const_freq:
        return window * magnitude * math.sin(w_min * t - w_min * const_freq), w_min
    if t <= record:
        span = record - const_freq
        freq = w_min * math.exp(b * (t - const_freq) / span)
        return window * magnitude * math.sin((w_min * span / b) * (math.exp(b * (t - const_freq) / span) - 1.0)), freq
    return 0.0, w_max


class SystemId(Stabilize):
    number = ModeNumber.SYSTEMID
    idle_when_landed = False      # its clock runs every run
    allows_flip = False
    has_manual_throttle = True

    def enter(self, fw: ModeVehicle) -> str | None:
        p = fw.params
        self.axis = int(p["SID_AXIS"])
        if self.axis == NONE:
            return "No axis selected, SID_AXIS = 0"
        if fw.armed and fw.land_complete and not fw.mode.has_manual_throttle:
            return ""
        super().enter(fw)
        self.f_start, self.f_stop = p["SID_F_START_HZ"], p["SID_F_STOP_HZ"]
        self.fade_in, self.record, self.fade_out = p["SID_T_FADE_IN"], p["SID_T_REC"], p["SID_T_FADE_OUT"]
        self.magnitude = p["SID_MAGNITUDE"]
        self.const_freq = 2.0 / self.f_start if self.f_start > 0.0 else math.inf     # two cycles at the start
        self.time = 0.0
        self.state = TESTING
        fw.statustext(SEV_INFO, f"SystemID Starting: axis={self.axis}")
        fw.logger.record("SIDS", fw.time_us, self.axis, self.magnitude, self.f_start, self.f_stop, self.fade_in,
                         self.const_freq if math.isfinite(self.const_freq) else 0.0, self.record, self.fade_out)
        return None

    def exit(self, fw: ModeVehicle) -> None:
        self._inject(fw, 0.0)

    def _stop(self, fw: ModeVehicle, text: str) -> None:
        self.state = STOPPED
        self._inject(fw, 0.0)
        fw.statustext(SEV_INFO, text)

    def _inject(self, fw: ModeVehicle, sample: float) -> None:
        """The chirp into the rate target or the mixer (the angle and throttle axes go in :meth:`run`)."""
        rate, mix = [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]
        if RATE_ROLL <= self.axis <= RATE_YAW:
            rate[self.axis - RATE_ROLL] = math.radians(sample)
        elif MIX_ROLL <= self.axis <= MIX_YAW:
            mix[self.axis - MIX_ROLL] = sample
        fw.cascade.attitude.sysid_rate_frd = (rate[0], rate[1], rate[2])
        fw.cascade.sysid_mix = (mix[0], mix[1], mix[2])

    def run(self, fw: ModeVehicle, dt: float) -> None:
        p = fw.params
        roll, pitch = pilot_lean(fw)
        yaw_rate = pilot_yaw_rate(fw)
        thrust = pilot_throttle(fw, fw.cascade.throttle_hover)
        if self.state == TESTING and (self.f_start <= 0.0 or self.f_stop <= 0.0 or self.fade_in < 0.0
                                      or self.record <= 0.0 or self.fade_out < 0.0
                                      or self.record <= self.const_freq):
            self._stop(fw, "SystemID Parameter Error")
        self.time += dt
        sample, freq = chirp(self.time - DELAY_S, self.magnitude, self.f_start, self.f_stop, self.fade_in,
                             self.fade_out, self.const_freq, self.record) if self.state == TESTING else (0.0, 0.0)
        if self.state == TESTING:
            lean = math.degrees(math.acos(max(-1.0, min(1.0, math.cos(fw.est.roll) * math.cos(fw.est.pitch)))))
            if fw.land_complete:
                self._stop(fw, "SystemID Stopped: Landed")
            elif lean * 100.0 > p["ANGLE_MAX"]:
                self._stop(fw, f"SystemID Stopped: lean={lean:f} max={p['ANGLE_MAX']:f}")
            elif self.time > DELAY_S + self.fade_in + self.const_freq + self.record + self.fade_out:
                self._stop(fw, "SystemID Finished")
        if self.state == TESTING:
            if self.axis in (INPUT_ROLL, RECOVER_ROLL):
                roll += math.radians(sample)
            elif self.axis in (INPUT_PITCH, RECOVER_PITCH):
                pitch += math.radians(sample)
            elif self.axis in (INPUT_YAW, RECOVER_YAW):
                yaw_rate += math.radians(sample)
            elif self.axis == MIX_THROTTLE:
                thrust += sample
            self._inject(fw, sample)
            e = fw.est
            ax, ay, az = e.accel_frd
            fw.logger.record("SIDD", fw.time_us, self.time, sample, freq / (2.0 * math.pi), math.degrees(e.p),
                             math.degrees(e.q), math.degrees(e.r), ax, ay, az)
            fw.logger.attitude(fw)
        self._fly(fw, roll, pitch, yaw_rate, max(0.0, thrust), dt)
