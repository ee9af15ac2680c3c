"""Robust offline tuning on the batch core: the cascade's gains that keep the worst member of a
robust set of vehicles within the flight-quality goals, in Table 2's four step responses.

The robust set (:func:`robust_set`): the default airframe nominal, with its mass and inertia 20 % off either
way (the firmware still set up for the nominal vehicle), in the plus geometry (the firmware set up for it), and
in a steady wind with gusts.  Each member flies the four steps of Table 2 from a hover (altitude +1 m, x +1 m,
y +1 m, heading +45 deg; the controllers on the simulator's state, AHRS_EKF_TYPE 10, as the paper's model knows
its state) and the x and y steps flown as users command them (GUIDED position targets 1 m from the estimate,
shaped: :meth:`sitl.core.batch.Batch.fly_to`; on the default sensor models and the navigation filter,
:class:`sitl.core.batch.Batch` with ``sensors=True``, measured on the estimate as LOCAL_POSITION_NED shows
it), one vehicle each, all members and all candidates of a generation in one batch
(:mod:`sitl.analysis.step_response` measures the same way).

The search (:func:`tune`) is a (1+lambda) evolution strategy in the logarithms of the gains of
:data:`GAINS` (rate, angle, position and altitude loops; the I terms keep their ratio to P): each generation
flies ``population`` candidates around the best so far, keeps the best if it is better, and widens or narrows
its steps by the 1/5th rule.  The cost (:func:`cost`) is the worst ratio of a figure to its goal over every
member and axis (Table 2's four steps and x and y flown as users command them, :data:`FLOWN_AXES`)
-- settling time to :data:`GOALS`, overshoot to 5 %, steady-state error to 2 %, the share
of the time the mixer hits a limit to 0.5 % -- plus a
twentieth of the mean settling ratio (to prefer the faster of two tunes within the goals), the maximum taken
softly so that the members near the worst count too, plus a hundredth of the gains' mean distance from
where they started (in log gain; each stays within 2x of it): of two tunes within the goals the nearer one.
A fixed seed per
member and axis makes the figures deterministic: the same seed tunes the same gains in as many generations.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from autopilot.params import ParameterRegistry
from sitl.analysis.step_response import AXES, BAND, STEP_SIZE, StepMetrics, reference_step, response_figures
from sitl.core.batch import Batch
from sitl.world.airframe import Airframe, load_airframe
from sitl.world.dynamics import S_PSI, S_X, S_Y, S_Z

GOALS = {"altitude": 2.0, "x": 3.0, "y": 3.0, "heading": 1.5}     # settling [s]: the flight goals
#: the steps flown as users command them (GUIDED position targets from the estimate, shaped: Batch.fly_to);
#: the tuner's axes are Table 2's then these.  Their settling goal is their reference's own settling time
#: (reference_step: ArduCopter's GUIDED shaping passes a 1 m target by 4.3 % and takes 4.36 s into the 2 %
#: band, so no gain brings a vehicle that follows it within Table 2's 3 s) plus FLOWN_TRACKING_S for the
#: vehicle to follow it; the overshoot goal stays 5 %.  (A heading target is not shaped; the flown altitude
#: step is not here: it is not jerk-limited and the robust set's members do not all follow its reference
#: within 2 s -- tools/step_response.py shows the nominal vehicle's.)
FLOWN_AXES = ("x flown", "y flown")
TUNE_AXES = AXES + FLOWN_AXES
FLOWN_TRACKING_S = 0.5           # a flown step settles at most this long after its reference alone [s]


def flown_goal_s(axis: str, reference: StepMetrics | None) -> float:
    """The settling goal [s] of ``axis`` (Table 2's name) flown as users command it, from its reference's own
    figures (:func:`reference_step`'s): for x and y (jerk-limited references) the reference's settling time
    plus FLOWN_TRACKING_S, if later than Table 2's goal; for the altitude (whose vehicle meets Table 2's 2 s,
    overtaking its reference's exponential tail) and the heading (not shaped) Table 2's goal."""
    if axis not in ("x", "y") or reference is None:
        return GOALS[axis]
    return max(GOALS[axis], reference.settle_s + FLOWN_TRACKING_S)


GOALS.update({f"{axis} flown": flown_goal_s(axis, reference_step(axis)) for axis in ("x", "y")})
OVERSHOOT_GOAL_PCT, SSE_GOAL_PCT = 5.0, 2.0        # (settled in the 2 % band implies the error within 2 %)
SATURATION_GOAL_PCT = 0.5         # the mixer at a limit for at most 0.5 % of the time after a step
SAMPLE_PERIODS = 4                                               # a response sample every 4 loop periods (10 ms)

#: the searched gains: each dimension's parameters move together (roll and pitch alike; an I term keeps its
#: ratio to its P)
GAINS: dict[str, tuple[str, ...]] = {
    "rate P (roll, pitch)": ("ATC_RAT_RLL_P", "ATC_RAT_PIT_P", "ATC_RAT_RLL_I", "ATC_RAT_PIT_I"),
    "rate D (roll, pitch)": ("ATC_RAT_RLL_D", "ATC_RAT_PIT_D"),
    "angle P (roll, pitch)": ("ATC_ANG_RLL_P", "ATC_ANG_PIT_P"),
    "yaw rate P": ("ATC_RAT_YAW_P", "ATC_RAT_YAW_I"),
    "heading P": ("ATC_ANG_YAW_P",),
    "position P": ("PSC_POSXY_P",),
    "velocity P (xy)": ("PSC_VELXY_P", "PSC_VELXY_I"),
    "altitude P": ("PSC_POSZ_P",),
    "climb rate P": ("PSC_VELZ_P", "PSC_VELZ_I"),
    "vertical accel P": ("PSC_ACCZ_P", "PSC_ACCZ_I"),
}
TUNED_NAMES = tuple(name for names in GAINS.values() for name in names)


@dataclass(frozen=True)
class Member:
    """One vehicle of the robust set: the airframe flown, the one the firmware is set up for, the air."""
    name: str
    airframe: Airframe
    firmware_airframe: Airframe
    wind_ned: tuple[float, float, float] = (0.0, 0.0, 0.0)
    turbulence: float = 0.0                  # gusts' standard deviation [m/s] (SIM_WIND_TURB)


def robust_set(kind: str = "full", wind_mps: float = 3.0, turbulence_mps: float = 0.3) -> list[Member]:
    """``full``: nominal, mass and inertia +-20 %, plus geometry, wind with gusts; ``nominal``: the first
    alone; ``quick``: nominal and the heavier, more inert vehicle in the wind (the tests' small set)."""
    x = load_airframe()
    plus = load_airframe("table1_plus")

    def scaled(name: str, mass: float = 1.0, inertia: float = 1.0) -> Member:
        return Member(name, x.scaled(mass, inertia), x)

    wind = (wind_mps * math.cos(math.radians(45.0)), wind_mps * math.sin(math.radians(45.0)), 0.0)
    if kind == "nominal":
        return [Member("nominal", x, x)]
    if kind == "quick":
        heavy = scaled("mass +20 %, inertia +20 %, wind", 1.2, 1.2)
        return [Member("nominal", x, x), dataclasses.replace(heavy, wind_ned=wind, turbulence=turbulence_mps)]
    if kind != "full":
        raise ValueError(f"robust set: full, quick or nominal, not {kind!r}")
    return [Member("nominal", x, x), scaled("mass +20 %", mass=1.2), scaled("mass -20 %", mass=0.8),
            scaled("inertia +20 %", inertia=1.2), scaled("inertia -20 %", inertia=0.8),
            Member("plus geometry", plus, plus),
            Member(f"wind {wind_mps:g} m/s, gusts {turbulence_mps:g}", x, x, wind, turbulence_mps)]


@dataclass
class Figures:
    """Table 2's figures, (candidates, members, axes) arrays: settling [s], overshoot [%], rise [s], SS error
    [%]; ``failed``: a vehicle that blew up (its figures inf)."""
    settle_s: np.ndarray
    overshoot_pct: np.ndarray
    rise_s: np.ndarray
    sse_pct: np.ndarray
    failed: np.ndarray
    saturated_pct: np.ndarray            # the share of the loop periods after the step with a mixer limit [%]
    horizon_s: float = math.inf          # how long the responses were flown after the step


def _fly(candidates: Sequence[dict], members: Sequence[Member], duration_s: float, settle_before_s: float,
         seed: int) -> tuple:
    """Every candidate on every member, the steps of :data:`TUNE_AXES` each, in one batch: (t, responses
    (vehicles, samples), start values, steps, failed), the vehicles in candidate, member, axis order."""
    c, m, a = len(candidates), len(members), len(TUNE_AXES)
    n = c * m * a
    airframes, firmware, params, winds, turb, seeds = [], [], [], [], [], []
    for ci in range(c):
        for mi, member in enumerate(members):
            for ai in range(a):
                airframes.append(member.airframe)
                firmware.append(member.firmware_airframe)
                params.append(candidates[ci])
                winds.append(member.wind_ned)
                turb.append(member.turbulence)
                seeds.append([seed, mi, ai])            # (the same noise and gusts for every candidate)
    b = Batch(n, airframes=airframes, params=params, firmware_airframe=firmware, winds_ned=winds,
              turbulence=turb, seeds=seeds, sensors=True)
    axis_of = np.tile(np.arange(a), c * m)
    paper = np.array([TUNE_AXES[i] not in FLOWN_AXES for i in axis_of])
    b.fly_on_simulator_state(paper)          # (Table 2's steps: on the simulator's state)
    b.run(settle_before_s)
    r = fly_steps(b, axis_of, duration_s)
    return r.t, r.ys, r.y0, r.step, r.failed, r.saturated_pct


@dataclass
class StepFlight:
    """What :func:`fly_steps` recorded: times from the step [s], the responses (vehicles, samples), the values
    before the step, the steps, the vehicles that failed, the share of the periods after the step with a
    mixer limit [%], the largest tilt [rad] (with ``tilt``)."""
    t: np.ndarray
    ys: np.ndarray
    y0: np.ndarray
    step: np.ndarray
    failed: np.ndarray
    saturated_pct: np.ndarray
    max_tilt: np.ndarray | None


def fly_steps(b: Batch, axis_of: np.ndarray, duration_s: float, tilt: bool = False) -> StepFlight:
    """Step each vehicle of a hovering batch on its axis (:func:`step_targets`) and record the responses
    every :data:`SAMPLE_PERIODS` loop periods for ``duration_s``."""
    read, y0, step = step_targets(b, axis_of)
    n = len(axis_of)
    samples = int(round(duration_s * 1e6 / (b.period_us * SAMPLE_PERIODS)))
    ys = np.empty((n, samples))
    max_tilt = np.zeros(n) if tilt else None
    for j in range(samples):
        b.step(SAMPLE_PERIODS)
        ys[:, j] = read(b)
        if max_tilt is not None:
            np.maximum(max_tilt, np.arccos(np.clip(np.cos(b.S[:, 0]) * np.cos(b.S[:, 2]), -1.0, 1.0)),
                       out=max_tilt)
    t = (np.arange(samples) + 1) * b.period_us * SAMPLE_PERIODS * 1e-6
    failed = b.failed | ~np.isfinite(ys).all(axis=1)
    return StepFlight(t, ys, y0, step, failed, b.saturated * 100.0 / (samples * SAMPLE_PERIODS), max_tilt)


def evaluate(candidates: Sequence[dict], members: Sequence[Member], duration_s: float = 9.0,
             settle_before_s: float = 6.0, seed: int = 1) -> Figures:
    """Table 2's figures of every candidate's gains (parameter values) on every member."""
    t, ys, y0, step, failed, saturated = _fly(candidates, members, duration_s, settle_before_s, seed)
    settle, overshoot, rise, sse = response_figures(t, ys, y0, step)
    for arr in (settle, overshoot, rise, sse):
        arr[failed] = np.inf
    shape = (len(candidates), len(members), len(TUNE_AXES))
    return Figures(settle.reshape(shape), overshoot.reshape(shape), rise.reshape(shape), sse.reshape(shape),
                   failed.reshape(shape), saturated.reshape(shape), duration_s)


def evaluate_traces(gains: dict, member: Member, duration_s: float = 9.0, settle_before_s: float = 6.0,
                    seed: int = 1) -> tuple[np.ndarray, np.ndarray]:
    """One member's four step responses (times [s] from the step; (axes, samples), from 0 towards the step
    [m] or [deg]), for plotting."""
    t, ys, y0, _, _, _ = _fly([gains], [member], duration_s, settle_before_s, seed)
    return t, ys - y0[:, None]


def step_targets(b: Batch, axis_of: np.ndarray) -> tuple[Callable[[Batch], np.ndarray], np.ndarray, np.ndarray]:
    """Step each vehicle of a batch hovering at 10 m over home on its axis (an index of :data:`TUNE_AXES`):
    Table 2's as raw targets, the flown ones as GUIDED targets 1 m from the estimate (:meth:`Batch.fly_to`):
    (the reader of the stepped quantities, their values before the step, the steps)."""
    n = len(axis_of)
    base = [TUNE_AXES[i].split()[0] for i in axis_of]
    flown = np.array([TUNE_AXES[i] in FLOWN_AXES for i in axis_of])
    targets = np.tile([0.0, 0.0, -10.0], (n, 1))
    targets[flown] = b.estimated_positions_ned()[flown]
    yaws = np.zeros(n)
    for i, axis in enumerate(base):
        if axis == "altitude":
            targets[i, 2] -= STEP_SIZE["altitude"]
        elif axis == "x":
            targets[i, 0] += STEP_SIZE["x"]
        elif axis == "y":
            targets[i, 1] += STEP_SIZE["y"]
        else:
            yaws[i] = math.radians(STEP_SIZE["heading"])
    read = _reader(axis_of)
    y0 = read(b)
    b.set_targets(targets, yaws)         # (the flown ones' path then moves theirs)
    if flown.any():
        b.fly_to(np.flatnonzero(flown), targets[flown])
    b.saturated[:] = 0.0
    return read, y0, np.array([STEP_SIZE[axis] for axis in base])


def _reader(axis_of: np.ndarray) -> Callable[[Batch], np.ndarray]:
    """The stepped quantity of each vehicle of a batch: altitude up [m], x, y [m], heading [deg] -- Table 2's
    from the simulator's state (the unwrapped yaw), the flown ones' from the estimate (LOCAL_POSITION_NED's)."""
    base = [TUNE_AXES[i].split()[0] for i in axis_of]
    flown = np.array([TUNE_AXES[i] in FLOWN_AXES for i in axis_of])
    column = np.array([{"altitude": S_Z, "x": S_X, "y": S_Y, "heading": S_PSI}[axis] for axis in base])
    estimated = np.array([{"altitude": 2, "x": 0, "y": 1, "heading": 3}[axis] for axis in base])
    sign = np.array([-1.0 if axis == "altitude" else 1.0 for axis in base])
    scale = np.array([math.degrees(1.0) if axis == "heading" else 1.0 for axis in base])
    rows = np.arange(len(axis_of))

    def read(b: Batch) -> np.ndarray:
        if not flown.any():
            return b.S[rows, column] * sign * scale
        e = np.column_stack([b.estimated_positions_ned(), b.estimated_yaws()])    # (N, E, D, yaw)
        return np.where(flown, e[rows, estimated], b.S[rows, column]) * sign * scale
    return read


def ratios(fig: Figures) -> np.ndarray:
    """(candidates, members, axes, 4): each figure over its goal (settling, overshoot, steady-state error, the
    share of the time the mixer hit a limit)."""
    goal = np.array([GOALS[a] for a in TUNE_AXES])
    sat = fig.saturated_pct / SATURATION_GOAL_PCT
    return np.stack([fig.settle_s / goal, fig.overshoot_pct / OVERSHOOT_GOAL_PCT, fig.sse_pct / SSE_GOAL_PCT,
                     sat], axis=-1)


SOFTMAX_T = 0.05        # the soft maximum's temperature: within a few hundredths of the worst ratio


def cost(fig: Figures) -> np.ndarray:
    """Per candidate: the worst ratio to a goal over the set (<= 1: every member within every goal) as a
    soft maximum (the ratios near the worst count a little too, so a step that helps them shows), plus a
    twentieth of the mean settling ratio.  A response still outside its band at the end counts as settling
    at the horizon, the more the further off it ended (so that of two unsettled tunes the nearer wins); a
    vehicle that blew up, infinitely."""
    r = ratios(fig)
    unsettled = np.isinf(fig.settle_s) & ~fig.failed
    goal = np.array([GOALS[a] for a in TUNE_AXES])
    late = fig.horizon_s * (1.0 + fig.sse_pct / (BAND * 100.0)) / goal
    r[..., 0] = np.where(unsettled, late, r[..., 0])
    r = r.reshape(r.shape[0], -1)
    finite = np.isfinite(r).all(axis=1)
    r = np.where(np.isfinite(r), r, 0.0)
    top = r.max(axis=1)
    soft = top + SOFTMAX_T * np.log(np.exp((r - top[:, None]) / SOFTMAX_T).sum(axis=1))
    mean_settle = r.reshape(len(fig.settle_s), -1, 4)[..., 0].mean(axis=1)
    return np.where(finite, soft + 0.05 * mean_settle, np.inf)


def gains_of(params: ParameterRegistry | dict) -> dict[str, float]:
    return {name: float(params[name]) for name in TUNED_NAMES}


SPAN = math.log(2.0)      # a gain stays within 2x of where the search started, either way
PULL = 0.01               # the cost of a gain's distance from its start (per dimension, in log gain)


def _apply(base: dict[str, float], logs: np.ndarray, registry: ParameterRegistry,
           origin: dict[str, float]) -> dict[str, float]:
    """``base`` with each dimension's parameters scaled by exp(log step), within 4x of ``origin`` and within
    their ranges."""
    out = dict(base)
    for (_, names), step in zip(GAINS.items(), logs):
        for name in names:
            spec = registry.spec(name)
            value = base[name] * math.exp(step)
            if origin[name] > 0.0:
                value = min(origin[name] * math.exp(SPAN), max(origin[name] * math.exp(-SPAN), value))
            out[name] = float(min(float(spec.max), max(float(spec.min), value)))
    return out


def _distance(gains: dict[str, float], origin: dict[str, float]) -> float:
    """The mean distance of the dimensions' first gains from their start [log gain]."""
    d = [abs(math.log(gains[names[0]] / origin[names[0]])) for names in GAINS.values()
         if gains[names[0]] > 0.0 and origin[names[0]] > 0.0]
    return sum(d) / len(d) if d else 0.0


@dataclass
class TuneResult:
    start: dict[str, float]
    best: dict[str, float]
    start_cost: float
    best_cost: float
    start_figures: Figures
    best_figures: Figures
    members: list[Member]
    generations: int
    wall_s: float
    history: list[float] = field(default_factory=list)

    @property
    def within_goals(self) -> bool:
        return bool((ratios(self.best_figures) <= 1.0).all())


def tune(start: dict[str, float] | None = None, members: Sequence[Member] | None = None, *,
         generations: int = 40, population: int = 10, sigma: float = 0.25, seed: int = 1,
         budget_s: float = math.inf, duration_s: float = 9.0, settle_before_s: float = 6.0,
         fixed: Sequence[str] = (), progress: Callable[[int, float, float], None] | None = None) -> TuneResult:
    """Search the gains of :data:`GAINS` from ``start`` (parameter values; default: the shipped defaults) for
    the lowest :func:`cost` over ``members`` (default: the full robust set); stops after ``generations`` or
    once ``budget_s`` of wall time is spent.  ``fixed``: parameters whose dimension is not searched (any of its
    names).  ``progress(generation, best cost, step)`` after each one."""
    unknown = set(fixed) - set(TUNED_NAMES)
    if unknown:
        raise ValueError(f"not a tuned gain: {', '.join(sorted(unknown))}")
    held = np.array([bool(set(names) & set(fixed)) for names in GAINS.values()])
    began = time.monotonic()
    registry = ParameterRegistry.from_defaults()
    base = gains_of(registry) if start is None else {**gains_of(registry), **{k: float(v) for k, v in start.items()
                                                                               if k in TUNED_NAMES}}
    members = list(members) if members is not None else robust_set()
    rng = np.random.default_rng(seed)
    fig0 = evaluate([base], members, duration_s, settle_before_s, seed)
    best, best_cost, best_fig = base, float(cost(fig0)[0]), fig0
    start_cost = best_cost
    history = [best_cost]
    step = sigma
    done = 0
    for g in range(generations):
        if time.monotonic() - began > budget_s:
            break
        logs = rng.normal(0.0, step, size=(population, len(GAINS)))
        logs[:, held] = 0.0
        candidates = [_apply(best, row, registry, base) for row in logs]
        fig = evaluate(candidates, members, duration_s, settle_before_s, seed)
        costs = cost(fig) + PULL * np.array([_distance(c, base) for c in candidates])
        k = int(np.argmin(costs))
        improved = int((costs < best_cost).sum())
        if costs[k] < best_cost:
            best, best_cost = candidates[k], float(costs[k])
            best_fig = Figures(fig.settle_s[k:k + 1], fig.overshoot_pct[k:k + 1], fig.rise_s[k:k + 1],
                               fig.sse_pct[k:k + 1], fig.failed[k:k + 1], fig.saturated_pct[k:k + 1],
                               fig.horizon_s)
        # the 1/5th success rule (per generation): wider while a fifth or more of the candidates improve
        step = step * (1.3 if improved >= population / 5.0 else 0.85)
        step = min(1.0, max(0.03, step))
        history.append(best_cost)
        done = g + 1
        if progress is not None:
            progress(done, best_cost, step)
    return TuneResult(base, best, start_cost, best_cost, fig0, best_fig, members, done,
                      time.monotonic() - began, history)


def parm_text(values: dict[str, float], header: Sequence[str] = ()) -> str:
    """An ArduPilot .parm file (``NAME VALUE`` lines, ``#`` comments) that ``xquad-sitl --params`` and
    MAVProxy's ``param load`` read."""
    lines = [f"# {h}" for h in header]
    lines += [f"{name} {_number(value)}" for name, value in values.items()]
    return "\n".join(lines) + "\n"


def _number(value: float) -> str:
    v = float(np.float32(value))                 # as the registry stores it (REAL32)
    return f"{v:.6g}"
