# Default airframe: Table 1 of "Modeling and Control of X-Shape Quadcopter",
# X geometry (ArduCopter quad-X motor order), physically correct rigid-body model.
# Every value is SI; the unit sits beside it.  Only `geometry` differs from
# table1_plus.yaml.
name: table1_x
geometry: x            # x | plus  (motor layout: see autopilot/mixer.py)
fidelity: rigid_body   # rigid_body | paper  (see sitl/dynamics.py)

mass: {value: 0.62, unit: kg}                   # m
inertia_xx: {value: 0.01, unit: kg m^2}         # I_xx
inertia_yy: {value: 0.01, unit: kg m^2}         # I_yy
inertia_zz: {value: 0.01, unit: kg m^2}         # I_zz
arm_length: {value: 0.187, unit: m}             # l, centre of gravity to each rotor
rotor_inertia: {value: 6.0e-5, unit: kg m^2}    # J_r
thrust_coefficient: {value: 3.13e-5, unit: N s^2}      # k_f, F_i = k_f * Omega_i^2  (8)
moment_coefficient: {value: 7.5e-7, unit: N m s^2}     # k_M, M_i = k_M * Omega_i^2  (9)
# K_t = diag(0.1, 0.1, 0.15) in Table 1: translational drag F_a = K_t * v  (16)
drag_translational: {value: [0.1, 0.1, 0.15], unit: N s/m}
# K_r = diag(0.1, 0, 0.15) in Table 1: rotational drag M_a = K_r * rate  (17).
# The 0 for pitch is a misprint: the frame is symmetric (I_xx = I_yy), so pitch
# has the roll value.  The `paper` fidelity uses the printed 0 anyway
# (drag_rotational_as_printed); `rigid_body` uses this corrected vector.
drag_rotational: {value: [0.1, 0.1, 0.15], unit: N m s}
drag_rotational_as_printed: {value: [0.1, 0.0, 0.15], unit: N m s}
gravity: {value: 9.81, unit: m/s^2}             # g as in the paper

# Not in Table 1 -- rotor limits and dynamics, chosen here:
# hover speed sqrt(m g / (4 k_f)) = 220.4 rad/s; the maximum below gives
# 4 k_f Omega_max^2 / (m g) = 2.52, a thrust-to-weight ratio of 2.5 (2.05 at
# MOT_SPIN_MAX 0.95).  It hovers at MOT_THST_HOVER 0.45, below half throttle as
# ArduPilot's setup guide asks: at 312 rad/s (a ratio of 2.0, hover 0.566) the
# mixer, which keeps yaw before throttle and centres on half throttle
# (AP_MotorsMatrix::output_armed_stabilizing), left less than a hover's thrust
# while yaw was saturated, and a long turn of this frame's weak yaw
# (k_M and K_r,z of Table 1: about 40 deg/s at full authority) sank the vehicle.
rotor_speed_min: {value: 40.0, unit: rad/s}     # armed idle, 3 % of hover thrust
rotor_speed_max: {value: 350.0, unit: rad/s}
motor_time_constant: {value: 0.02, unit: s}     # first-order lag of rotor speed
# R_mot = 0.6 (ohm) and K_mot = 5.2 of Table 1 are not used.  The paper never
# uses them either (no motor equation appears in (1)-(46)), and they cannot be
# taken as an SI DC-motor model: tau = J_r R / K^2 = 6e-5 * 0.6 / 5.2^2 = 1.3 us
# would make the motors instantaneous.  They are kept here for completeness.
motor_resistance: {value: 0.6, unit: ohm}
motor_torque_constant: {value: 5.2, unit: unspecified}
