"""Position and altitude control (the paper's section VI-A and VI-D, cascaded).

Horizontal: position error -> velocity target (P, limited to WPNAV_SPEED) ->
velocity PID -> NED acceleration, limited by the lean-angle limit, -> desired
roll and pitch after rotating by the current yaw from the inertial into the
heading frame (the paper's "conversion from the inertial frame to body frame").

Vertical: altitude error -> climb-rate target (P, limited by WPNAV_SPEED_UP/DN, or in the modes flown
from the sticks by PILOT_SPEED_UP/DN, as those modes' set_max_speed_accel_U_cm)
-> velocity PID -> vertical acceleration target -> acceleration PID on the
measured acceleration -> throttle, as AC_PosControl: ``throttle = hover +
0.001 * PID(accel target, accel measured)`` in cm/s^2 (PSC_ACCZ_* in
ArduCopter's units), the hover throttle MOT_THST_HOVER as feed-forward; the
motors add the tilt compensation (angle boost).

The velocity PIDs run in cm/s -> cm/s^2 as ArduCopter's (PSC_VELXY_IMAX,
PSC_VELZ_IMAX in cm/s^2; P, I, D do not depend on the unit).

The loops' arithmetic is :func:`autopilot.core.position_xy` and :func:`autopilot.core.altitude` (they run
compiled in the flight core); their state and gains live in the firmware's
:class:`autopilot.core.FastLoop`.  These classes configure them from the parameters, reset them and show
their state.
"""

from __future__ import annotations

import math

from autopilot import core
from autopilot.params import ParamSource
from autopilot.pid import check_gains

CM = core.CM        # ArduCopter's position controller works in cm


def _gains(params: ParamSource, group: str, out_limit: float = math.inf) -> list[float]:
    values = (params[group + "_P"], params[group + "_I"], params[group + "_D"], params[group + "_FF"],
              params[group + "_IMAX"], params[group + "_FLTD"])
    check_gains(*values)
    return core.gain_set(*values, -out_limit, out_limit)


class HorizontalController:
    def __init__(self, fast: core.FastLoop) -> None:
        self.fast = fast
        self.lean_max = 0.0                   # [rad]

    def configure(self, params: ParamSource) -> None:
        self.lean_max = math.radians(params.scaled("ANGLE_MAX"))
        fast = self.fast
        fast.configure(core.G_HPID, _gains(params, "PSC_VELXY"))
        g = fast.g
        g[core.G_HPOS_P], g[core.G_SPEED_MAX], g[core.G_LEAN_MAX] = (params["PSC_POSXY_P"], params.scaled("WPNAV_SPEED"),
                                                                     self.lean_max)

    def reset(self) -> None:
        fast = self.fast
        core.pid_reset(fast.f, core.H_PID_N)
        core.pid_reset(fast.f, core.H_PID_E)
        fast.f[core.H_LIMITED] = 0.0

    @property
    def vel_target(self) -> tuple[float, float]:
        """NE [m/s]."""
        v = self.fast.values(core.H_VEL_T, core.H_VEL_T + 2)
        return v[0], v[1]

    @property
    def accel_target(self) -> tuple[float, float]:
        """NE [m/s^2]."""
        v = self.fast.values(core.H_ACCEL_T, core.H_ACCEL_T + 2)
        return v[0], v[1]

    @property
    def roll_target(self) -> float:
        """[rad]"""
        return float(self.fast.f[core.H_ROLL_T])

    @property
    def pitch_target(self) -> float:
        """[rad]"""
        return float(self.fast.f[core.H_PITCH_T])

    @property
    def limited(self) -> bool:
        """The lean limit cut the last acceleration demand."""
        return self.fast.f[core.H_LIMITED] != 0.0


def pilot_speeds(params: ParamSource) -> tuple[float, float]:
    """The pilot's climb and descent rate limits [m/s] (Mode::get_pilot_speed_dn: PILOT_SPEED_DN 0 is
    PILOT_SPEED_UP)."""
    up = abs(params.scaled("PILOT_SPEED_UP"))
    return up, abs(params.scaled("PILOT_SPEED_DN")) or up


class VerticalController:
    def __init__(self, fast: core.FastLoop) -> None:
        self.fast = fast
        self._limits = {False: (0.0, 0.0), True: (0.0, 0.0)}   # (up, down) [m/s]: WPNAV's, the pilot's
        self._pilot = False

    def configure(self, params: ParamSource) -> None:
        fast = self.fast
        accel_max = params.scaled("WPNAV_ACCEL_Z")               # [m/s^2], limit of the acceleration target
        fast.configure(core.G_VPID_VEL, _gains(params, "PSC_VELZ", accel_max * CM))
        fast.configure(core.G_VPID_ACC, _gains(params, "PSC_ACCZ"))
        g = fast.g
        g[core.G_VPOS_P], g[core.G_ACC_FILTER] = params["PSC_POSZ_P"], params["PSC_ACCZ_FLTE"]
        self._limits = {False: (params.scaled("WPNAV_SPEED_UP"), params.scaled("WPNAV_SPEED_DN")),
                        True: pilot_speeds(params)}
        self.use_pilot_speeds(self._pilot)

    def use_pilot_speeds(self, pilot: bool) -> None:
        """Limit the climb rate by PILOT_SPEED_UP/DN (the modes flown from the sticks, CIRCLE) or by
        WPNAV_SPEED_UP/DN (the rest): what each mode's init sets in AC_PosControl."""
        self._pilot = pilot
        g = self.fast.g
        g[core.G_SPEED_UP], g[core.G_SPEED_DN] = self._limits[pilot]

    def reset(self, accel_meas: float = 0.0) -> None:
        core.vertical_reset(self.fast.f, accel_meas)

    @property
    def vel_target(self) -> float:
        """NED, down positive [m/s]."""
        return float(self.fast.f[core.V_VEL_T])

    @property
    def accel_target(self) -> float:
        """NED [m/s^2]."""
        return float(self.fast.f[core.V_ACCEL_T])

    @property
    def accel_meas(self) -> float:
        """The filtered measured a_z (NED) [m/s^2]."""
        return float(self.fast.f[core.V_ACCEL_MEAS])

    @property
    def throttle(self) -> float:
        """0..1, before the angle boost."""
        return float(self.fast.f[core.V_THROTTLE])
