"""The paper's experiment (section VIII, Table 2): four step responses from hover.

Each run places the vehicle in hover, lets the firmware hold it for
``settle_before`` seconds, then steps one target -- altitude +1 m, x +1 m,
y +1 m or heading +45 deg -- and records the response in lockstep.
:func:`step_metrics` reduces a response to Table 2's figures.

Two ways of stepping: the paper's (``flown=False``: the raw target handed to the position controller,
no path shaping) and the way users command it (``flown=True``: booted, armed and taken off in GUIDED
with the default sensors and navigation filter, then a position target 1 m from where the estimate
says the vehicle is, through GUIDED's shaping -- what a SET_POSITION_TARGET_LOCAL_NED does).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field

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
    rise_s: float          # 10 % -> 90 % of the step
    settle_s: float        # last exit from the +-2 % band, from the step
    overshoot_pct: float   # peak beyond the step, in % of the step
    sse_pct: float         # |final value - target| in % of the step (mean over the last 10 %)


def _crossing(t, n, i, level):
    """Linear interpolation of the time where n crosses ``level`` between samples i-1 and i."""
    if i == 0:
        return t[0]
    t0, t1, n0, n1 = t[i - 1], t[i], n[i - 1], n[i]
    if n1 == n0:
        return t1
    return t0 + (level - n0) * (t1 - t0) / (n1 - n0)


def step_metrics(t, y, y0: float, step: float, band: float = 0.02) -> StepMetrics:
    """Figures of a step response ``y(t)`` from ``y0`` by ``step`` (t = 0 at the step).

    Rise time 10-90 %, settling time into a +-``band`` band (fraction of the
    step) counted from t = 0, overshoot and steady-state error in % of the step.
    """
    if len(t) != len(y) or len(t) < 2:
        raise ValueError("t and y must have the same length, at least 2")
    if step == 0 or not math.isfinite(step):
        raise ValueError(f"step must be finite and non-zero, got {step!r}")
    n = [(v - y0) / step for v in y]
    i10 = next((i for i, v in enumerate(n) if v >= 0.1), None)
    i90 = next((i for i, v in enumerate(n) if v >= 0.9), None)
    rise = math.inf if i10 is None or i90 is None else _crossing(t, n, i90, 0.9) - _crossing(t, n, i10, 0.1)
    last_out = max((i for i, v in enumerate(n) if abs(v - 1.0) > band), default=None)
    if last_out is None:
        settle = t[0]
    elif last_out == len(n) - 1:
        settle = math.inf
    else:
        nxt = last_out + 1
        level = 1.0 + band if n[last_out] > 1.0 else 1.0 - band
        settle = _crossing(t, n, nxt, level)
    overshoot = max(0.0, max(n) - 1.0) * 100.0
    tail = n[-max(1, len(n) // 10):]
    sse = abs(sum(tail) / len(tail) - 1.0) * 100.0
    return StepMetrics(rise, settle, overshoot, sse)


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

    def row(self) -> dict:
        return {"axis": self.axis, **(asdict(self.metrics) if self.metrics is not None else {})}


GUIDED = 4                   # ArduCopter's mode number
FLOWN_SETTLE_S = 12.0        # a flown step's hover after the takeoff's climb, before it steps


def run_step(axis: str, airframe: Airframe | None = None, params: ParameterRegistry | None = None,
             firmware_airframe: Airframe | None = None, settle_before: float = 5.0,
             duration: float = 15.0, altitude: float = 10.0, flown: bool = False) -> StepRun:
    """Fly one of the paper's step responses in lockstep and measure it (``flown``: as users command it,
    see the module's docstring)."""
    if axis not in AXES:
        raise ValueError(f"axis must be one of {', '.join(AXES)}, got {axis!r}")
    h = Harness(airframe, params, firmware_airframe=firmware_airframe)
    fw = h.firmware
    size = STEP_SIZE[axis]
    read = {"altitude": lambda s: -s.z, "x": lambda s: s.x, "y": lambda s: s.y,       # altitude up [m]
            "heading": lambda s: math.degrees(s.psi)}[axis]                            # the unwrapped state
    if flown:
        h.run_for(0.1)
        for ok, why in (fw.set_mode(GUIDED), fw.arm(False), fw.takeoff(altitude)):
            if not ok:
                raise RuntimeError(f"flown step: {why}")
        h.run_for(altitude / 2.0 + FLOWN_SETTLE_S)
        e = fw.est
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
    run.y0 = read(h.vehicle.state)
    run.target = run.y0 + size
    t0 = h.time_us

    def record(hh: Harness) -> None:
        run.t.append((hh.time_us - t0) * 1e-6)
        run.y.append(read(hh.vehicle.state))
        speeds = hh.commands.rotor_speed
        run.rotor_min = min(run.rotor_min, min(speeds))
        run.rotor_max = max(run.rotor_max, max(speeds))
        if hh.mixer_saturated():
            run.saturated_steps += 1

    h.run_for(duration, record)
    run.metrics = step_metrics(run.t, run.y, run.y0, size)
    return run


