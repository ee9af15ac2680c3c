"""Rigid-body dynamics of the quadcopter: pure functions of (state, inputs, airframe).

Frames and units: inertial frame NED (x north, y east, z down) [m], body frame
FRD, ZYX Euler angles (phi roll, theta pitch, psi yaw) [rad], SI throughout.

The state is the 12-vector of equation (18), in the paper's order::

    X = (phi, w_x, theta, w_y, psi, w_z, x, vx, y, vy, z, vz)

where ``w`` are the angular rates: body rates (p, q, r) [rad/s] in the
``rigid_body`` fidelity, Euler rates (phi_dot, theta_dot, psi_dot) in the
``paper`` fidelity, which -- like the paper -- assumes R_r = I of (2) and
treats the two as the same.

The inputs are the rotors' wrench from :meth:`sitl.rotors.RotorSet.wrench` --
thrust U1 [N] along -z_frd, body moments (M_x, M_y, M_z) [N m] and the rotors'
net speed Omega_r [rad/s] -- followed by the wind (north, east, down) [m/s]
(:func:`inputs`).  Both are held over an integration step (zero-order hold).
Departure from the paper: its drag (16) is K_t times the velocity over the
ground, which is the velocity through the air only in still air; here the drag
acts on the velocity relative to the wind, v - v_wind (the same in still air).

Two fidelities:

``paper``
    Equations (36)-(38) and (44)-(46) exactly as printed: Euler-rate states,
    drag coefficients used as printed (k_t and k_r multiply the rates without
    division by mass or inertia, K_r = diag(0.1, 0, 0.15) with its 0), and the
    gyroscopic term of (37) with the printed sign (-a4 phi_dot Omega_r).
    (35) prints 1/I_xx for U4; (38) prints b3 = 1/I_zz, which is used.

``rigid_body``
    The physically correct form: Euler's equation (4),
    J w' = M_B - w x (J w) - w x (0, 0, J_r Omega_r) - K_r w, in body rates,
    with the full Euler-rate kinematics (inverse of R_r in (2)); the drag of
    (16)-(17) divided by mass and inertia as the N s/m and N m s units of Table 1
    imply, the rotational drag taken on the body rates (the moment opposes the
    body's angular velocity), and K_r's pitch entry corrected to the roll value
    (symmetric frame).  Departures from the print, each marked below:
    (40)'s rotation matrix has misprints in entries (1,2) and (2,3) (only its
    third column, which (41)-(43) use correctly, matters for thrust); (34)
    prints the gyroscopic term with the wrong sign (expanding (32) gives
    +J_r/I_yy phi_dot Omega_r); (35) prints 1/I_xx where 1/I_zz belongs.
"""

from __future__ import annotations

from collections.abc import Callable
from math import cos, sin
from typing import NamedTuple

from sitl.airframe import Airframe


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


Derivative = Callable[[tuple, tuple, Airframe], tuple]

NO_WIND = (0.0, 0.0, 0.0)


def inputs(wrench: tuple, wind_ned: tuple = NO_WIND) -> tuple:
    """(U1, M_x, M_y, M_z, Omega_r, wind_n, wind_e, wind_d): what the derivatives take besides the state."""
    return tuple(wrench) + tuple(wind_ned)


class RigidBodyCoefficients(NamedTuple):
    """What the rigid-body equations need of an airframe, precomputed once (the physics runs 400+ times a second)."""

    inv_ixx: float      # 1 / I_xx [1/(kg m^2)]
    inv_iyy: float
    inv_izz: float
    izz_iyy: float      # I_zz - I_yy [kg m^2], of w x J w
    ixx_izz: float      # I_xx - I_zz
    iyy_ixx: float      # I_yy - I_xx
    krx: float          # rotational drag K_r [N m s]
    kry: float
    krz: float
    ktx_m: float        # translational drag K_t / m [1/s]
    kty_m: float
    ktz_m: float
    inv_m: float        # 1 / m [1/kg]
    j_r: float          # rotor inertia J_r [kg m^2]
    g: float            # gravity [m/s^2]


def rigid_body_coefficients(af: Airframe) -> RigidBodyCoefficients:
    ixx, iyy, izz = af.inertia_xx, af.inertia_yy, af.inertia_zz
    krx, kry, krz = af.drag_rotational
    ktx, kty, ktz = af.drag_translational
    m = af.mass
    return RigidBodyCoefficients(1.0 / ixx, 1.0 / iyy, 1.0 / izz, izz - iyy, ixx - izz, iyy - ixx, krx, kry, krz,
                                 ktx / m, kty / m, ktz / m, 1.0 / m, af.rotor_inertia, af.gravity)


def rigid_body_derivatives(s: tuple, u: tuple, k: RigidBodyCoefficients) -> tuple:
    """dX/dt of the rigid-body model (Euler's equation (4) and Newton's (14)), from precomputed coefficients;
    ``u`` as :func:`inputs` builds it."""
    phi, p, theta, q, psi, r, x, vx, y, vy, z, vz = s
    thrust, mx, my, mz, omega_r, wind_n, wind_e, wind_d = u
    sphi, cphi = sin(phi), cos(phi)
    sth, cth = sin(theta), cos(theta)
    spsi, cpsi = sin(psi), cos(psi)
    # Euler rates from body rates: inverse of R_r in (2)
    qr = sphi * q + cphi * r
    # (4): J w' = M_B - w x J w - w x (0,0,J_r Omega_r) - K_r w   (gyro sign per (32), not (34))
    h = k.j_r * omega_r
    # (14) with (39): m a = m g e_z + R_ned_frd (0, 0, -U1) - K_t (v - v_wind) ; third column of R as in (41)-(43)
    tm = thrust * k.inv_m
    return (p + qr * sth / cth,
            (mx - k.izz_iyy * q * r - q * h - k.krx * p) * k.inv_ixx,
            cphi * q - sphi * r,
            (my - k.ixx_izz * r * p + p * h - k.kry * q) * k.inv_iyy,
            qr / cth,
            (mz - k.iyy_ixx * p * q - k.krz * r) * k.inv_izz,
            vx, -tm * (cphi * sth * cpsi + sphi * spsi) - k.ktx_m * (vx - wind_n),
            vy, -tm * (cphi * sth * spsi - sphi * cpsi) - k.kty_m * (vy - wind_e),
            vz, k.g - tm * cphi * cth - k.ktz_m * (vz - wind_d))


def derivatives_rigid_body(s: tuple, u: tuple, af: Airframe) -> tuple:
    """dX/dt of the rigid-body model (Euler's equation (4) and Newton's (14)) for an airframe."""
    return rigid_body_derivatives(s, u, rigid_body_coefficients(af))


def derivatives_paper(s: tuple, u: tuple, af: Airframe) -> tuple:
    """dX/dt exactly as printed in (36)-(38) and (44)-(46) (drag on the velocity relative to the wind)."""
    x1, x2, x3, x4, x5, x6, x7, x8, x9, x10, x11, x12 = s
    thrust, mx, my, mz, omega_r, wind_n, wind_e, wind_d = u
    ixx, iyy, izz = af.inertia_xx, af.inertia_yy, af.inertia_zz
    a1 = (iyy - izz) / ixx
    a2 = af.rotor_inertia / ixx
    a3 = (izz - ixx) / iyy
    a4 = af.rotor_inertia / iyy
    a5 = (ixx - iyy) / izz
    krx, kry, krz = af.drag_rotational_as_printed
    ktx, kty, ktz = af.drag_translational
    # b1 U2 = (l / I_xx) U2 = M_x / I_xx, likewise b2 U3 and b3 U4 (30)
    phi_dd = mx / ixx - a2 * x4 * omega_r + a1 * x4 * x6 - krx * x2            # (36)
    theta_dd = my / iyy - a4 * x2 * omega_r + a3 * x2 * x6 - kry * x4          # (37)
    psi_dd = mz / izz + a5 * x2 * x4 - krz * x6                                # (38)
    s1, c1, s3, c3, s5, c5 = sin(x1), cos(x1), sin(x3), cos(x3), sin(x5), cos(x5)
    tm = thrust / af.mass
    x_dd = -tm * (s1 * s5 + c1 * c5 * s3) - ktx * (x8 - wind_n)               # (44)
    y_dd = -tm * (c1 * s5 * s3 - c5 * s1) - kty * (x10 - wind_e)              # (45)
    z_dd = af.gravity - tm * (c1 * c3) - ktz * (x12 - wind_d)                  # (46)
    return (x2, phi_dd, x4, theta_dd, x6, psi_dd, x8, x_dd, x10, y_dd, x12, z_dd)


DERIVATIVES: dict[str, Derivative] = {"rigid_body": derivatives_rigid_body, "paper": derivatives_paper}


def integrand(af: Airframe) -> tuple[Callable, object]:
    """(f, k) for :func:`rk4_step` such that f(X, u, k) is dX/dt of ``af``'s fidelity, with what f
    needs of the airframe precomputed where that pays (the rigid-body model)."""
    if af.fidelity == "rigid_body":
        return rigid_body_derivatives, rigid_body_coefficients(af)
    return DERIVATIVES[af.fidelity], af


def rk4_step(f: Derivative, s: tuple, u: tuple, af, dt: float) -> tuple:
    """One classical Runge-Kutta step of dX/dt = f(X, u, af) with the inputs ``u`` held constant.

    ``af`` is passed through to ``f``: an :class:`Airframe`, or what :func:`integrand` precomputed of it.

    Written out component by component: building the stage states with
    ``zip`` costs ten times the derivative itself in CPython.
    """
    x0, x1, x2, x3, x4, x5, x6, x7, x8, x9, x10, x11 = s
    h = 0.5 * dt
    a0, a1, a2, a3, a4, a5, a6, a7, a8, a9, a10, a11 = f(s, u, af)
    b0, b1, b2, b3, b4, b5, b6, b7, b8, b9, b10, b11 = f(
        (x0 + h * a0, x1 + h * a1, x2 + h * a2, x3 + h * a3, x4 + h * a4, x5 + h * a5,
         x6 + h * a6, x7 + h * a7, x8 + h * a8, x9 + h * a9, x10 + h * a10, x11 + h * a11), u, af)
    c0, c1, c2, c3, c4, c5, c6, c7, c8, c9, c10, c11 = f(
        (x0 + h * b0, x1 + h * b1, x2 + h * b2, x3 + h * b3, x4 + h * b4, x5 + h * b5,
         x6 + h * b6, x7 + h * b7, x8 + h * b8, x9 + h * b9, x10 + h * b10, x11 + h * b11), u, af)
    d0, d1, d2, d3, d4, d5, d6, d7, d8, d9, d10, d11 = f(
        (x0 + dt * c0, x1 + dt * c1, x2 + dt * c2, x3 + dt * c3, x4 + dt * c4, x5 + dt * c5,
         x6 + dt * c6, x7 + dt * c7, x8 + dt * c8, x9 + dt * c9, x10 + dt * c10, x11 + dt * c11), u, af)
    k = dt / 6.0
    return (x0 + k * (a0 + 2.0 * (b0 + c0) + d0), x1 + k * (a1 + 2.0 * (b1 + c1) + d1),
            x2 + k * (a2 + 2.0 * (b2 + c2) + d2), x3 + k * (a3 + 2.0 * (b3 + c3) + d3),
            x4 + k * (a4 + 2.0 * (b4 + c4) + d4), x5 + k * (a5 + 2.0 * (b5 + c5) + d5),
            x6 + k * (a6 + 2.0 * (b6 + c6) + d6), x7 + k * (a7 + 2.0 * (b7 + c7) + d7),
            x8 + k * (a8 + 2.0 * (b8 + c8) + d8), x9 + k * (a9 + 2.0 * (b9 + c9) + d9),
            x10 + k * (a10 + 2.0 * (b10 + c10) + d10), x11 + k * (a11 + 2.0 * (b11 + c11) + d11))
