"""The paper's experiment (section VIII, Table 2): four step responses from hover.

Each run places the vehicle in hover, lets the firmware hold it for
``settle_before`` seconds, then steps one target -- altitude +1 m, x +1 m,
y +1 m or heading +45 deg -- and records the response in lockstep.
:func:`step_metrics` reduces a response to Table 2's figures.

Two ways of stepping: the paper's (``flown=False``: the raw target handed to the position controller,
no path shaping, the controllers flying on the simulator's state -- AHRS_EKF_TYPE 10 -- as the paper's
model knows its state) and the way users command it (``flown=True``: booted, armed and taken off in
GUIDED with the default sensors and navigation filter, then a position target 1 m from where the
estimate says the vehicle is, through GUIDED's shaping -- what a SET_POSITION_TARGET_LOCAL_NED does --
measured on the estimate, what LOCAL_POSITION_NED shows and the target was given in; the truth's
figures beside, ``StepRun.truth``: they differ by the navigation error, the GPS's resolution of ~1 cm
included).
"""

from __future__ import annotations

import functools
import math
from dataclasses import asdict, dataclass, field

import numpy as np

from autopilot.params import ParameterRegistry
from sitl.app.harness import Harness
from sitl.world.airframe import Airframe

#: The paper's Table 2: axis -> (step, settling [s], overshoot [%], rise [s]).
PAPER_TABLE2 = {
    "altitude": {"step": "1 m", "settle_s": 19.00, "overshoot_pct": 12.3, "rise_s": 1.98,
                 "kp": -0.11817, "ki": -7.4193e-3, "kd": -4.01806e-1},
    "x": {"step": "1 m", "settle_s": 90.00, "overshoot_pct": 5.0, "rise_s": 24.48,
          "kp": 2.7236e-9, "ki": 0.0, "kd": 1.7165e-5},
    "y": {"step": "1 m", "settle_s": 97.00, "overshoot_pct": 8.0, "rise_s": 27.72,
          "kp": -1.0440e-8, "ki": 0.0, "kd": -2.3970e-5},
    "heading": {"step": "45 deg", "settle_s": 9.22, "overshoot_pct": 10.0, "rise_s": 1.55,
                "kp": 2.9623e-3, "ki": 0.0, "kd": 9.24190e-2},
}
AXES = ("altitude", "x", "y", "heading")
STEP_SIZE = {"altitude": 1.0, "x": 1.0, "y": 1.0, "heading": 45.0}   # [m] or [deg]


@dataclass(frozen=True)
class StepMetrics:
    rise_s: float          # 10 % -> 90 % of the way to the final value
    settle_s: float        # last exit from the +-2 % band around the final value, from the step
    overshoot_pct: float   # peak beyond the final value, in % of the way there
    sse_pct: float         # |final value - target| in % of the step (the final value: the mean over the last 10 %)


BAND = 0.02                  # the settling band: 2 % of the step (Table 2)
ANSWERED = 0.5               # a response that ends short of half its step has not answered it


def response_figures(t, y, y0, step, band: float = BAND) -> tuple:
    """Table 2's figures of many step responses at once: ``y`` (responses, samples) at times ``t`` from the step,
    each from ``y0`` by ``step`` (responses,); (settle, overshoot, rise, sse) arrays.

    As MATLAB's ``stepinfo`` measures them (the paper's figures): against the response's own final value (the
    mean over its last 10 %) -- rise time 10 -> 90 % of the way there, settling time the last exit from the
    +-``band`` band around it (in parts of the way), overshoot beyond it -- and the steady-state error
    between that final value and the target, in % of the step.  A vehicle flying on its GPS ends within the
    receiver's resolution of the target (1e-7 deg, ~1 cm), which the steady-state error shows and the others
    do not.  A response that ends short of half the step is measured against the step itself."""
    t = np.asarray(t, dtype=float)
    y = np.atleast_2d(np.asarray(y, dtype=float))
    n = (y - np.asarray(y0, dtype=float).reshape(-1, 1)) / np.asarray(step, dtype=float).reshape(-1, 1)
    tail = max(1, n.shape[1] // 10)
    final = n[:, -tail:].mean(axis=1)
    sse = np.abs(final - 1.0) * 100.0
    ref = np.where(final > ANSWERED, final, 1.0)
    m = n / ref[:, None]                                          # 0 -> 1 at the final value
    rows = np.arange(m.shape[0])
    last = m.shape[1] - 1

    def crossing(i: np.ndarray, level: np.ndarray) -> np.ndarray:
        """The time ``m`` crosses ``level`` between samples i - 1 and i (interpolated)."""
        j = np.maximum(i - 1, 0)
        m0, m1 = m[rows, j], m[rows, i]
        frac = np.divide(level - m0, m1 - m0, out=np.ones_like(m0), where=m1 != m0)
        return np.where(i == 0, t[0], t[j] + np.clip(frac, 0.0, 1.0) * (t[i] - t[j]))

    def first(level: float) -> np.ndarray:
        above = m >= level
        return np.where(above.any(axis=1), crossing(np.argmax(above, axis=1), np.full(len(m), level)), np.inf)

    rise = first(0.9) - first(0.1)
    outside = np.abs(m - 1.0) > band
    last_out = np.where(outside.any(axis=1), last - np.argmax(outside[:, ::-1], axis=1), -1)
    nxt = np.minimum(last_out + 1, last)
    level = np.where(m[rows, np.maximum(last_out, 0)] > 1.0, 1.0 + band, 1.0 - band)
    settle = np.where(last_out < 0, t[0], np.where(last_out >= last, np.inf, crossing(nxt, level)))
    overshoot = np.maximum(0.0, m.max(axis=1) - 1.0) * 100.0
    return settle, overshoot, rise, sse


def step_metrics(t, y, y0: float, step: float, band: float = BAND) -> StepMetrics:
    """Table 2's figures of one step response ``y(t)`` from ``y0`` by ``step`` (t = 0 at the step):
    :func:`response_figures`'s."""
    if len(t) != len(y) or len(t) < 2:
        raise ValueError("t and y must have the same length, at least 2")
    if step == 0 or not math.isfinite(step):
        raise ValueError(f"step must be finite and non-zero, got {step!r}")
    settle, overshoot, rise, sse = response_figures(t, [y], [y0], [step], band)
    return StepMetrics(float(rise[0]), float(settle[0]), float(overshoot[0]), float(sse[0]))


@dataclass
class StepRun:
    axis: str
    t: list = field(default_factory=list)          # [s] from the step
    y: list = field(default_factory=list)          # response [m] or [deg], in the step's sense
    target: float = 0.0
    y0: float = 0.0
    rotor_min: float = math.inf                    # lowest rotor command while armed [rad/s]
    rotor_max: float = 0.0                         # highest rotor command [rad/s]
    saturated_steps: int = 0                       # loop periods with any mixer limit active
    metrics: StepMetrics | None = None
    truth: StepMetrics | None = None               # a flown step's figures on the simulator's truth

    def row(self) -> dict:
        return {"axis": self.axis, **(asdict(self.metrics) if self.metrics is not None else {})}


def reference_step(axis: str, params: ParameterRegistry | None = None) -> StepMetrics | None:
    """Table 2's figures of a flown step's reference alone: the path GUIDED shapes a position target 1 m off
    along (:meth:`Harness.guided_reference`, at the WPNAV_* limits and PSC_JERK_XY of ``params``), which no
    gain can make a vehicle follow faster than it moves.  ArduCopter's horizontal reference passes the
    target by ~4 % and settles into the 2 % band in ~4.4 s (shape_pos_vel_accel's damping of 1/sqrt(2)); the
    vertical one (not jerk-limited) in ~2.1 s.  None for the heading (a yaw target is turned to, not
    shaped)."""
    if axis not in AXES:
        raise ValueError(f"axis must be one of {', '.join(AXES)}, got {axis!r}")
    if axis == "heading":
        return None
    return _shipped_reference(axis) if params is None else _reference(axis, params)


@functools.cache
def _shipped_reference(axis: str) -> StepMetrics:
    """reference_step with the shipped parameters, once per process (the tuner's goals are made of it at
    import, the tools and tests ask again; StepMetrics is frozen)."""
    return _reference(axis, None)


def _reference(axis: str, params: ParameterRegistry | None) -> StepMetrics:
    size = STEP_SIZE[axis]
    along = {"altitude": 2, "x": 0, "y": 1}[axis]
    offset = [0.0, 0.0, 0.0]
    offset[along] = -size if axis == "altitude" else size
    t, pos = Harness(None, params).guided_reference((offset[0], offset[1], offset[2]), REFERENCE_S)
    sign = -1.0 if axis == "altitude" else 1.0
    return step_metrics(t, [sign * p[along] for p in pos], 0.0, size)


REFERENCE_S = 15.0           # how long reference_step follows the reference [s] (as step_response's duration)
GUIDED = 4                   # ArduCopter's mode number
FLOWN_SETTLE_S = 12.0        # a flown step's hover after the takeoff's climb, before it steps


def run_step(axis: str, airframe: Airframe | None = None, params: ParameterRegistry | None = None,
             firmware_airframe: Airframe | None = None, settle_before: float = 5.0,
             duration: float = 15.0, altitude: float = 10.0, flown: bool = False) -> StepRun:
    """Fly one of the paper's step responses in lockstep and measure it (``flown``: as users command it,
    see the module's docstring)."""
    if axis not in AXES:
        raise ValueError(f"axis must be one of {', '.join(AXES)}, got {axis!r}")
    if not flown:
        own = ParameterRegistry.from_defaults()
        if params is not None:
            own.update(params.values())
        own.set("AHRS_EKF_TYPE", 10)         # (the paper's model knows its state)
        params = own
    h = Harness(airframe, params, firmware_airframe=firmware_airframe)
    fw = h.firmware
    size = STEP_SIZE[axis]
    read = {"altitude": lambda s: -s.z, "x": lambda s: s.x, "y": lambda s: s.y,       # altitude up [m]
            "heading": lambda s: math.degrees(s.psi)}[axis]                            # the unwrapped state
    e = fw.est
    estimated = {"altitude": lambda: -e.z, "x": lambda: e.x, "y": lambda: e.y,
                 "heading": lambda: math.degrees(e.yaw)}[axis]
    truth: list = []
    if flown:
        h.run_for(0.1)
        for ok, why in (fw.set_mode(GUIDED), fw.arm(False), fw.takeoff(altitude)):
            if not ok:
                raise RuntimeError(f"flown step: {why}")
        h.run_for(altitude / 2.0 + FLOWN_SETTLE_S)
        here, yaw = (e.x, e.y, e.z), e.yaw
        target = {"altitude": (e.x, e.y, e.z - size), "x": (e.x + size, e.y, e.z),
                  "y": (e.x, e.y + size, e.z), "heading": here}[axis]
        why = fw.guided_position(target, yaw + math.radians(size) if axis == "heading" else yaw)
        if why:
            raise RuntimeError(f"flown step: {why}")
    else:
        start = (0.0, 0.0, -altitude)
        h.start_hover(start, 0.0)
        h.run_for(settle_before)
        target = {"altitude": (0.0, 0.0, -altitude - size), "x": (size, 0.0, -altitude),
                  "y": (0.0, size, -altitude), "heading": start}[axis]
        fw.set_position_target(target, math.radians(size) if axis == "heading" else 0.0)
    run = StepRun(axis)
    run.y0 = estimated() if flown else read(h.vehicle.state)
    run.target = run.y0 + size
    truth0 = read(h.vehicle.state)
    t0 = h.time_us
    heading = [run.y0]

    def record(hh: Harness) -> None:
        run.t.append((hh.time_us - t0) * 1e-6)
        if flown:
            y = estimated()
            if axis == "heading":       # (the estimate's yaw wraps: unwrapped as it goes)
                y = heading[0] + (y - heading[0] + 180.0) % 360.0 - 180.0
                heading[0] = y
            run.y.append(y)
            truth.append(read(hh.vehicle.state))
        else:
            run.y.append(read(hh.vehicle.state))
        speeds = hh.commands.rotor_speed
        run.rotor_min = min(run.rotor_min, min(speeds))
        run.rotor_max = max(run.rotor_max, max(speeds))
        if hh.mixer_saturated():
            run.saturated_steps += 1

    h.run_for(duration, record)
    run.metrics = step_metrics(run.t, run.y, run.y0, size)
    if flown:
        run.truth = step_metrics(run.t, truth, truth0, size)
    return run


