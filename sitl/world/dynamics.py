"""The quadcopter's physics -- the paper's model, in one place: rigid-body dynamics, rotors, ground contact,
a push -- as plain functions over flat float arrays that run as Python and, compiled by numba, inside the
flight core (:mod:`sitl.core.flightcore`).  Nothing else in the project integrates the vehicle:
:class:`sitl.world.vehicle.Vehicle` is a readable view of the state array these functions advance.

Frames and units: inertial frame NED (x north, y east, z down) [m], body frame FRD, ZYX Euler angles (phi
roll, theta pitch, psi yaw) [rad], SI throughout.

The state (:data:`STATE`) begins with the 12-vector of equation (18), in the paper's order::

    X = (phi, w_x, theta, w_y, psi, w_z, x, vx, y, vy, z, vz)

where ``w`` are the angular rates: body rates (p, q, r) [rad/s] in the ``rigid_body`` fidelity, Euler rates
(phi_dot, theta_dot, psi_dot) in the ``paper`` fidelity, which -- like the paper -- assumes R_r = I of (2)
and treats the two as the same; then the four rotor speeds [rad/s], the on-ground flag, the last step's
mean acceleration NED [m/s^2] and the crashed flag (a touchdown faster than :data:`CRASH_SPEED` or tilted
past 60 degrees leaves the vehicle broken where it lies, on the ground for good).

The rotors (:func:`rotor_wrench`) give the thrust U1 [N] along -z_frd, body moments (M_x, M_y, M_z) [N m]
-- equations (8), (9), (13) -- and the rotors' net speed Omega_r [rad/s] of (4); the motors follow their
commands with a first-order lag (:func:`lag_alpha`).  Inputs and the wind are held over a step (zero-order
hold) integrated by classical Runge-Kutta.  Departure from the paper: its drag (16) is K_t times the
velocity over the ground, which is the velocity through the air only in still air; here the drag acts on
the velocity relative to the wind, v - v_wind (the same in still air).

Two fidelities:

``paper`` (:func:`paper_derivatives`)
    Equations (36)-(38) and (44)-(46) exactly as printed: Euler-rate states, drag coefficients used as
    printed (k_t and k_r multiply the rates without division by mass or inertia, K_r = diag(0.1, 0, 0.15)
    with its 0), and the gyroscopic term of (37) with the printed sign (-a4 phi_dot Omega_r).  (35) prints
    1/I_xx for U4; (38) prints b3 = 1/I_zz, which is used.

``rigid_body`` (:func:`rigid_body_derivatives`)
    The physically correct form: Euler's equation (4), J w' = M_B - w x (J w) - w x (0, 0, J_r Omega_r)
    - K_r w, in body rates, with the full Euler-rate kinematics (inverse of R_r in (2)); the drag of
    (16)-(17) divided by mass and inertia as the N s/m and N m s units of Table 1 imply, the rotational drag
    taken on the body rates (the moment opposes the body's angular velocity), and K_r's pitch entry corrected
    to the roll value (symmetric frame).  Departures from the print, each marked below: (40)'s rotation
    matrix has misprints in entries (1,2) and (2,3) (only its third column, which (41)-(43) use correctly,
    matters for thrust); (34) prints the gyroscopic term with the wrong sign (expanding (32) gives
    +J_r/I_yy phi_dot Omega_r); (35) prints 1/I_xx where 1/I_zz belongs.

Layouts (each declared once, by name): the state :data:`STATE`, the airframe's coefficients
:data:`COEFFICIENTS` (:func:`coefficients`), the inputs of a step :data:`INPUTS` (rotor commands, wind,
push, motor lag, step, each motor's thrust factor -- SIM_ENGINE_FAIL / SIM_ENGINE_MUL -- and the supply's
share of the rotors' top speed, the battery's voltage over its full voltage) and the state's trigonometry
:data:`TRIG` (the cosines and sines of its angles as the sensors found them, valid until the state
moves: the first Runge-Kutta stage takes them instead of computing the same six numbers again).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from autopilot.layout import Layout
from sitl.world.airframe import Airframe

# --- the state ---------------------------------------------------------------------------------------------
STATE = Layout("the vehicle's state")
S_PHI, S_P, S_THETA, S_Q, S_PSI, S_R, S_X, S_VX, S_Y, S_VY, S_Z, S_VZ = STATE.fields_of(
    "S_PHI", "S_P", "S_THETA", "S_Q", "S_PSI", "S_R", "S_X", "S_VX", "S_Y", "S_VY", "S_Z", "S_VZ")
S_ROTOR = STATE.field("S_ROTOR", 4)          # rotor speeds [rad/s]
S_GROUND = STATE.field("S_GROUND")           # 1.0 resting on the ground
S_ACCEL = STATE.field("S_ACCEL", 3)          # the last step's mean acceleration NED [m/s^2]
S_CRASHED = STATE.field("S_CRASHED")         # 1.0 broken where it lies
STATE_LEN = STATE.size
RIGID = 12                                   # the rigid-body states, S_PHI .. S_VZ

# --- the airframe's coefficients ---------------------------------------------------------------------------
COEFFICIENTS = Layout("the airframe's coefficients")
K_INV_IXX, K_INV_IYY, K_INV_IZZ = COEFFICIENTS.fields_of("K_INV_IXX", "K_INV_IYY", "K_INV_IZZ")   # [1/(kg m^2)]
K_IZZ_IYY, K_IXX_IZZ, K_IYY_IXX = COEFFICIENTS.fields_of("K_IZZ_IYY", "K_IXX_IZZ", "K_IYY_IXX")   # of w x J w
K_KR = COEFFICIENTS.field("K_KR", 3)         # rotational drag K_r [N m s] (corrected)
K_KT_M = COEFFICIENTS.field("K_KT_M", 3)     # translational drag K_t / m [1/s]
K_INV_M, K_JR, K_G = COEFFICIENTS.fields_of("K_INV_M", "K_JR", "K_G")   # 1/m [1/kg], J_r [kg m^2], g [m/s^2]
K_KF, K_KM, K_ARM = COEFFICIENTS.fields_of("K_KF", "K_KM", "K_ARM")     # k_f [N s^2], k_M [N m s^2], l [m]
K_WMIN, K_WMAX, K_WEIGHT = COEFFICIENTS.fields_of("K_WMIN", "K_WMAX", "K_WEIGHT")   # [rad/s], [rad/s], m g [N]
K_LAYOUT = COEFFICIENTS.field("K_LAYOUT", 12)   # per rotor: x, y [arm lengths] and spin (+1 CW), as ROTOR_LAYOUTS
K_PAPER = COEFFICIENTS.field("K_PAPER")      # 1.0: the paper fidelity's equations (below), else the rigid body's
K_PAPER_A = COEFFICIENTS.field("K_PAPER_A", 5)   # a1 .. a5 of (30)
K_PAPER_KR = COEFFICIENTS.field("K_PAPER_KR", 3)   # K_r as printed [N m s]
K_PAPER_KT = COEFFICIENTS.field("K_PAPER_KT", 3)   # K_t as printed [N s/m]
K_INERTIA = COEFFICIENTS.field("K_INERTIA", 3)     # I_xx, I_yy, I_zz [kg m^2]
K_LEN = COEFFICIENTS.size

# --- the inputs of a step -------------------------------------------------------------------------------------
INPUTS = Layout("a physics step's inputs")
U_COMMAND = INPUTS.field("U_COMMAND", 4)     # rotor-speed commands [rad/s]
U_WIND = INPUTS.field("U_WIND", 3)           # the air's velocity NED [m/s]
U_SHOVE = INPUTS.field("U_SHOVE", 3)         # a push FRD [m/s^2] (SIM_SHOVE_*)
U_ALPHA, U_DT = INPUTS.fields_of("U_ALPHA", "U_DT")   # the motor lag's factor over a step; the step [s]
U_MOTOR = INPUTS.field("U_MOTOR", 4)         # each motor's thrust factor
U_SUPPLY = INPUTS.field("U_SUPPLY")          # the supply's share of the rotors' top speed
U_LEN = INPUTS.size

# --- the state's trigonometry -------------------------------------------------------------------------------
TRIG = Layout("the state's trigonometry")
T_CR, T_SR, T_CP, T_SP, T_CY, T_SY = TRIG.fields_of("T_CR", "T_SR", "T_CP", "T_SP", "T_CY", "T_SY")
T_VALID = TRIG.field("T_VALID")              # 1.0: still the state's (no step since)
T_AHEAD = TRIG.field("T_AHEAD")              # the flight core's note that the next loop period is sensed already
T_STOP = TRIG.field("T_STOP")                # and why its run stopped (sitl.core.flightcore's STOP_*)
T_LEN = TRIG.size

CRASH_SPEED = 5.0          # [m/s] a touchdown faster than this (or tilted past 60 degrees) is a crash
CRASH_COS_TILT = 0.5       # cos 60 deg

_S = 1.0 / math.sqrt(2.0)
#: (x_frd, y_frd) in arm lengths and spin (+1 CW seen from above, -1 CCW), per rotor, in the airframe's motor
#: order (the ASCII diagrams are in ``autopilot/mixer.py``, which the firmware must match; ``tests/test_mixer.py``
#: checks that it does): ``plus`` -- rotors 1, 3 on the body x axis (front, back), 2, 4 on the y axis (right,
#: left), 1 and 3 CCW, 2 and 4 CW (equations (10)-(13)); ``x`` -- ArduCopter's quad-X: 1 front-right CCW,
#: 2 back-left CCW, 3 front-left CW, 4 back-right CW, each arm at 45 degrees.
ROTOR_LAYOUTS = {
    "plus": ((1.0, 0.0, -1), (0.0, 1.0, 1), (-1.0, 0.0, -1), (0.0, -1.0, 1)),
    "x": ((_S, _S, -1), (-_S, -_S, -1), (_S, -_S, 1), (-_S, _S, 1)),
}


class State(NamedTuple):
    """The 12-state vector X of (18)."""

    phi: float = 0.0
    p: float = 0.0       # roll rate (body p in rigid_body, phi_dot in paper)
    theta: float = 0.0
    q: float = 0.0       # pitch rate
    psi: float = 0.0
    r: float = 0.0       # yaw rate
    x: float = 0.0
    vx: float = 0.0
    y: float = 0.0
    vy: float = 0.0
    z: float = 0.0
    vz: float = 0.0


def coefficients(af: Airframe) -> np.ndarray:
    """What the physics needs of an airframe, in :data:`COEFFICIENTS` order (:data:`K_LEN` floats)."""
    k = np.zeros(K_LEN)
    ixx, iyy, izz = af.inertia_xx, af.inertia_yy, af.inertia_zz
    m = af.mass
    k[K_INV_IXX], k[K_INV_IYY], k[K_INV_IZZ] = 1.0 / ixx, 1.0 / iyy, 1.0 / izz
    k[K_IZZ_IYY], k[K_IXX_IZZ], k[K_IYY_IXX] = izz - iyy, ixx - izz, iyy - ixx
    k[K_KR:K_KR + 3] = af.drag_rotational
    k[K_KT_M:K_KT_M + 3] = [kt / m for kt in af.drag_translational]
    k[K_INV_M], k[K_JR], k[K_G] = 1.0 / m, af.rotor_inertia, af.gravity
    k[K_KF], k[K_KM], k[K_ARM] = af.thrust_coefficient, af.moment_coefficient, af.arm_length
    k[K_WMIN], k[K_WMAX], k[K_WEIGHT] = af.rotor_speed_min, af.rotor_speed_max, m * af.gravity
    k[K_LAYOUT:K_LAYOUT + 12] = [v for x, y, spin in ROTOR_LAYOUTS[af.geometry] for v in (x, y, float(spin))]
    k[K_PAPER] = 1.0 if af.fidelity == "paper" else 0.0
    k[K_PAPER_A:K_PAPER_A + 5] = ((iyy - izz) / ixx, af.rotor_inertia / ixx, (izz - ixx) / iyy,
                                  af.rotor_inertia / iyy, (ixx - iyy) / izz)
    k[K_PAPER_KR:K_PAPER_KR + 3] = af.drag_rotational_as_printed
    k[K_PAPER_KT:K_PAPER_KT + 3] = af.drag_translational
    k[K_INERTIA:K_INERTIA + 3] = ixx, iyy, izz
    return k


def lag_alpha(tau: float, dt: float) -> float:
    """The motor lag's step factor over ``dt``: 1 - exp(-dt / tau), exact for a command held over dt."""
    return 1.0 - math.exp(-dt / tau)


def rigid_body_derivatives(sphi, cphi, sth, cth, spsi, cpsi, p, q, r, vx, vy, vz, thrust, mx, my, mz, omega_r,
                           wn, we, wd, k):
    """dX/dt of the rigid-body model (Euler's equation (4) and Newton's (14)), the angles' sines and cosines
    given (the positions do not enter)."""
    # Euler rates from body rates: inverse of R_r in (2)
    qr = sphi * q + cphi * r
    # (4): J w' = M_B - w x J w - w x (0,0,J_r Omega_r) - K_r w   (gyro sign per (32), not (34))
    h = k[K_JR] * omega_r
    # (14) with (39): m a = m g e_z + R_ned_frd (0, 0, -U1) - K_t (v - v_wind) ; third column of R as in (41)-(43)
    tm = thrust * k[K_INV_M]
    return (p + qr * sth / cth,
            (mx - k[K_IZZ_IYY] * q * r - q * h - k[K_KR] * p) * k[K_INV_IXX],
            cphi * q - sphi * r,
            (my - k[K_IXX_IZZ] * r * p + p * h - k[K_KR + 1] * q) * k[K_INV_IYY],
            qr / cth,
            (mz - k[K_IYY_IXX] * p * q - k[K_KR + 2] * r) * k[K_INV_IZZ],
            vx, -tm * (cphi * sth * cpsi + sphi * spsi) - k[K_KT_M] * (vx - wn),
            vy, -tm * (cphi * sth * spsi - sphi * cpsi) - k[K_KT_M + 1] * (vy - we),
            vz, k[K_G] - tm * cphi * cth - k[K_KT_M + 2] * (vz - wd))


def paper_derivatives(s1, c1, s3, c3, s5, c5, x2, x4, x6, x8, x10, x12, thrust, mx, my, mz, omega_r, wn, we, wd,
                      k):
    """dX/dt exactly as printed in (36)-(38) and (44)-(46) (drag on the velocity relative to the wind), the
    angles' sines and cosines given."""
    a1, a2, a3, a4, a5 = k[K_PAPER_A], k[K_PAPER_A + 1], k[K_PAPER_A + 2], k[K_PAPER_A + 3], k[K_PAPER_A + 4]
    # b1 U2 = (l / I_xx) U2 = M_x / I_xx, likewise b2 U3 and b3 U4 (30)
    phi_dd = mx / k[K_INERTIA] - a2 * x4 * omega_r + a1 * x4 * x6 - k[K_PAPER_KR] * x2            # (36)
    theta_dd = my / k[K_INERTIA + 1] - a4 * x2 * omega_r + a3 * x2 * x6 - k[K_PAPER_KR + 1] * x4  # (37)
    psi_dd = mz / k[K_INERTIA + 2] + a5 * x2 * x4 - k[K_PAPER_KR + 2] * x6                         # (38)
    tm = thrust * k[K_INV_M]
    x_dd = -tm * (s1 * s5 + c1 * c5 * s3) - k[K_PAPER_KT] * (x8 - wn)                             # (44)
    y_dd = -tm * (c1 * s5 * s3 - c5 * s1) - k[K_PAPER_KT + 1] * (x10 - we)                        # (45)
    z_dd = k[K_G] - tm * (c1 * c3) - k[K_PAPER_KT + 2] * (x12 - wd)                               # (46)
    return (x2, phi_dd, x4, theta_dd, x6, psi_dd, x8, x_dd, x10, y_dd, x12, z_dd)


def derivatives_trig(sphi, cphi, sth, cth, spsi, cpsi, p, q, r, vx, vy, vz, thrust, mx, my, mz, omega_r, wn, we, wd,
                     k):
    """dX/dt of the airframe's fidelity, the angles' sines and cosines given."""
    if k[K_PAPER] != 0.0:
        return paper_derivatives(sphi, cphi, sth, cth, spsi, cpsi, p, q, r, vx, vy, vz, thrust, mx, my, mz,
                                 omega_r, wn, we, wd, k)
    return rigid_body_derivatives(sphi, cphi, sth, cth, spsi, cpsi, p, q, r, vx, vy, vz, thrust, mx, my, mz,
                                  omega_r, wn, we, wd, k)


def derivatives(phi, p, theta, q, psi, r, vx, vy, vz, thrust, mx, my, mz, omega_r, wn, we, wd, k):
    """dX/dt of the airframe's fidelity at these angles, rates and velocities (the positions do not enter)."""
    return derivatives_trig(math.sin(phi), math.cos(phi), math.sin(theta), math.cos(theta), math.sin(psi),
                            math.cos(psi), p, q, r, vx, vy, vz, thrust, mx, my, mz, omega_r, wn, we, wd, k)


def rotor_lag(s, u, k) -> None:
    """The rotors' first-order lag towards their commands over one step (each command clamped to the rotors'
    range, 0 for none or a non-number; a sagging supply lowers them all)."""
    alpha = u[U_ALPHA]
    lo, hi = k[K_WMIN], k[K_WMAX]
    supply = u[U_SUPPLY]
    for i in range(4):
        c = u[U_COMMAND + i]
        w = s[S_ROTOR + i]
        if not c > 0.0:
            c = 0.0
        elif c > hi:
            c = hi
        elif c < lo:
            c = lo
        if supply != 1.0:
            c *= supply
        s[S_ROTOR + i] = w + alpha * (c - w)


def rotor_wrench(s, u, k):
    """(thrust [N], M_x, M_y, M_z [N m], Omega_r [rad/s]) of the rotors at their speeds: thrust along -z_frd; a
    rotor at (x, y) adds M_x = -y F, M_y = x F; a CCW rotor adds M_z = +k_M Omega^2, a CW one -k_M Omega^2;
    each motor's thrust and torque scaled by its factor (a failed motor)."""
    kf, km, arm = k[K_KF], k[K_KM], k[K_ARM]
    thrust = mx = my = mz = omega_r = 0.0
    for i in range(4):
        b = K_LAYOUT + 3 * i
        x, y, spin = k[b], k[b + 1], k[b + 2]
        w = s[S_ROTOR + i]
        w2 = w * w * u[U_MOTOR + i]
        f = kf * w2
        thrust += f
        mx -= y * f
        my += x * f
        mz -= spin * km * w2
        omega_r += spin * w
    return thrust, mx * arm, my * arm, mz, omega_r


def is_crash(vz, roll, pitch) -> bool:
    """A touchdown at ``vz`` [m/s, down] and this attitude [rad] breaks the vehicle: faster than
    :data:`CRASH_SPEED` or tilted past 60 degrees."""
    return vz > CRASH_SPEED or math.cos(roll) * math.cos(pitch) < CRASH_COS_TILT


def physics_step(s, u, k, n, t):
    """Advance the state ``s`` in place by ``n`` steps of ``u[U_DT]`` seconds with the inputs ``u`` held: the
    rotors' lag and wrench, then -- unless resting on the ground (or crashed) under too little thrust -- the
    equations integrated by classical Runge-Kutta, a push, and the ground plane; ``t``: the state's
    trigonometry, taken where still valid, invalid afterwards."""
    dt = u[U_DT]
    wn, we, wd = u[U_WIND], u[U_WIND + 1], u[U_WIND + 2]
    fx, fy, fz = u[U_SHOVE], u[U_SHOVE + 1], u[U_SHOVE + 2]
    shove = fx != 0.0 or fy != 0.0 or fz != 0.0
    for _ in range(n):
        rotor_lag(s, u, k)
        thrust, mx, my, mz, omega_r = rotor_wrench(s, u, k)
        # resting level on the ground until thrust (or a push up) lifts it
        if s[S_GROUND] != 0.0:
            if s[S_CRASHED] != 0.0 or (thrust <= k[K_WEIGHT] and not (shove and fz < 0.0)):
                s[S_ACCEL] = s[S_ACCEL + 1] = s[S_ACCEL + 2] = 0.0
                continue
            s[S_GROUND] = 0.0
        x0, x1, x2, x3, x4, x5 = s[S_PHI], s[S_P], s[S_THETA], s[S_Q], s[S_PSI], s[S_R]
        x6, x7, x8, x9, x10, x11 = s[S_X], s[S_VX], s[S_Y], s[S_VY], s[S_Z], s[S_VZ]
        hh = 0.5 * dt
        if t[T_VALID] != 0.0:              # the sensors' trigonometry of this state: the same numbers
            t[T_VALID] = 0.0
            a0, a1, a2, a3, a4, a5, a6, a7, a8, a9, a10, a11 = derivatives_trig(
                t[T_SR], t[T_CR], t[T_SP], t[T_CP], t[T_SY], t[T_CY], x1, x3, x5, x7, x9, x11, thrust, mx, my, mz,
                omega_r, wn, we, wd, k)
        else:
            a0, a1, a2, a3, a4, a5, a6, a7, a8, a9, a10, a11 = derivatives(
                x0, x1, x2, x3, x4, x5, x7, x9, x11, thrust, mx, my, mz, omega_r, wn, we, wd, k)
        b0, b1, b2, b3, b4, b5, b6, b7, b8, b9, b10, b11 = derivatives(
            x0 + hh * a0, x1 + hh * a1, x2 + hh * a2, x3 + hh * a3, x4 + hh * a4, x5 + hh * a5,
            x7 + hh * a7, x9 + hh * a9, x11 + hh * a11, thrust, mx, my, mz, omega_r, wn, we, wd, k)
        c0, c1, c2, c3, c4, c5, c6, c7, c8, c9, c10, c11 = derivatives(
            x0 + hh * b0, x1 + hh * b1, x2 + hh * b2, x3 + hh * b3, x4 + hh * b4, x5 + hh * b5,
            x7 + hh * b7, x9 + hh * b9, x11 + hh * b11, thrust, mx, my, mz, omega_r, wn, we, wd, k)
        d0, d1, d2, d3, d4, d5, d6, d7, d8, d9, d10, d11 = derivatives(
            x0 + dt * c0, x1 + dt * c1, x2 + dt * c2, x3 + dt * c3, x4 + dt * c4, x5 + dt * c5,
            x7 + dt * c7, x9 + dt * c9, x11 + dt * c11, thrust, mx, my, mz, omega_r, wn, we, wd, k)
        kk = dt / 6.0
        n0 = x0 + kk * (a0 + 2.0 * (b0 + c0) + d0)
        n1 = x1 + kk * (a1 + 2.0 * (b1 + c1) + d1)
        n2 = x2 + kk * (a2 + 2.0 * (b2 + c2) + d2)
        n3 = x3 + kk * (a3 + 2.0 * (b3 + c3) + d3)
        n4 = x4 + kk * (a4 + 2.0 * (b4 + c4) + d4)
        n5 = x5 + kk * (a5 + 2.0 * (b5 + c5) + d5)
        n6 = x6 + kk * (a6 + 2.0 * (b6 + c6) + d6)
        n7 = x7 + kk * (a7 + 2.0 * (b7 + c7) + d7)
        n8 = x8 + kk * (a8 + 2.0 * (b8 + c8) + d8)
        n9 = x9 + kk * (a9 + 2.0 * (b9 + c9) + d9)
        n10 = x10 + kk * (a10 + 2.0 * (b10 + c10) + d10)
        n11 = x11 + kk * (a11 + 2.0 * (b11 + c11) + d11)
        if shove:
            # ArduPilot SITL's add_shove_forces: a body-frame acceleration besides the rotors', integrated as the
            # velocity change it makes over the step, through R_ned_frd of the state at its start (the IMU feels
            # it through the step's acceleration)
            cr, sr = math.cos(x0), math.sin(x0)
            cp, sp = math.cos(x2), math.sin(x2)
            cy, sy = math.cos(x4), math.sin(x4)
            n7 += ((cp * cy) * fx + (sr * sp * cy - cr * sy) * fy + (cr * sp * cy + sr * sy) * fz) * dt
            n9 += ((cp * sy) * fx + (sr * sp * sy + cr * cy) * fy + (cr * sp * sy - sr * cy) * fz) * dt
            n11 += ((-sp) * fx + (sr * cp) * fy + (cr * cp) * fz) * dt
        if n10 >= 0.0 and n11 >= 0.0:
            # touchdown: stop on the ground plane, level, keeping the heading and the position -- or, hitting
            # it hard or tilted, broken where it lies (a crash: its attitude kept, for good)
            if is_crash(n11, n0, n2):
                s[S_CRASHED] = 1.0
            else:
                n0 = n2 = 0.0
            n1 = n3 = n5 = n7 = n9 = n10 = n11 = 0.0
            s[S_GROUND] = 1.0
        inv = 1.0 / dt
        s[S_ACCEL] = (n7 - x7) * inv
        s[S_ACCEL + 1] = (n9 - x9) * inv
        s[S_ACCEL + 2] = (n11 - x11) * inv
        s[S_PHI], s[S_P], s[S_THETA], s[S_Q], s[S_PSI], s[S_R] = n0, n1, n2, n3, n4, n5
        s[S_X], s[S_VX], s[S_Y], s[S_VY], s[S_Z], s[S_VZ] = n6, n7, n8, n9, n10, n11


#: the functions of this module compiled into the flight core, callees before callers
COMPILED = (rigid_body_derivatives, paper_derivatives, derivatives_trig, derivatives, rotor_lag, rotor_wrench,
            is_crash, physics_step)
