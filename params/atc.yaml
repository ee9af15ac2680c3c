group: ATC
description: >
  Attitude controller (ArduCopter AC_AttitudeControl names).  Angle loops are
  P controllers from angle error to a body-rate target; rate loops are PIDs
  from rate error to an angular-acceleration command, which the firmware turns
  into a moment with the model inertia (MDL_I*).  Units are SI, unlike
  ArduPilot's normalised outputs, so the numbers differ from ArduCopter's.
pid_groups:
  ATC_RAT_RLL:
    description: roll body-rate PID
    unit_in: rad/s
    unit_out: rad/s^2
    P: 40.0
    I: 400.0
    D: 0.0
    IMAX: {default: 40.0}
    FLTD: 40.0
  ATC_RAT_PIT:
    description: pitch body-rate PID
    unit_in: rad/s
    unit_out: rad/s^2
    P: 40.0
    I: 400.0
    D: 0.0
    IMAX: {default: 40.0}
    FLTD: 40.0
  ATC_RAT_YAW:
    description: yaw body-rate PID
    unit_in: rad/s
    unit_out: rad/s^2
    P: 30.0
    I: 300.0
    D: 0.0
    IMAX: {default: 30.0}
    FLTD: 20.0
params:
  ATC_ANG_RLL_P:
    {type: REAL32, default: 8.0, min: 0.0, max: 100.0, unit: 1/s,
     description: "roll angle P gain, angle error [rad] to roll-rate target [rad/s]"}
  ATC_ANG_PIT_P:
    {type: REAL32, default: 8.0, min: 0.0, max: 100.0, unit: 1/s,
     description: "pitch angle P gain, angle error [rad] to pitch-rate target [rad/s]"}
  ATC_ANG_YAW_P:
    {type: REAL32, default: 4.0, min: 0.0, max: 100.0, unit: 1/s,
     description: "heading P gain, yaw error [rad] (shortest way round) to yaw-rate target [rad/s]"}
  ATC_RATE_R_MAX:
    {type: REAL32, default: 360.0, min: 0.0, max: 1080.0, unit: deg/s,
     description: "roll-rate target limit, 0 = unlimited"}
  ATC_RATE_P_MAX:
    {type: REAL32, default: 360.0, min: 0.0, max: 1080.0, unit: deg/s,
     description: "pitch-rate target limit, 0 = unlimited"}
  ATC_RATE_Y_MAX:
    {type: REAL32, default: 40.0, min: 0.0, max: 1080.0, unit: deg/s,
     description: "yaw-rate target limit, 0 = unlimited"}
  ANGLE_MAX:
    {type: INT16, default: 3000, min: 1000, max: 8000, unit: cdeg,
     description: "maximum lean angle (roll and pitch) in every mode"}
  ATC_ACCEL_R_MAX:
    {type: REAL32, default: 110000.0, min: 0.0, max: 720000.0, unit: cdeg/s^2,
     description: "roll acceleration limit: slew limit of the roll-rate target, 0 = unlimited"}
  ATC_ACCEL_P_MAX:
    {type: REAL32, default: 110000.0, min: 0.0, max: 720000.0, unit: cdeg/s^2,
     description: "pitch acceleration limit: slew limit of the pitch-rate target, 0 = unlimited"}
  ATC_ACCEL_Y_MAX:
    {type: REAL32, default: 27000.0, min: 0.0, max: 720000.0, unit: cdeg/s^2,
     description: "yaw acceleration limit: slew limit of the yaw-rate target, 0 = unlimited"}
