group: ATC
description: >
  Attitude controller (ArduCopter AC_AttitudeControl names and units).  Angle
  loops are P controllers from angle error to a body-rate target; rate loops
  are PIDs from rate error [rad/s] to a normalised roll, pitch or yaw command
  (-1..1) that the motors mix (AP_MotorsMatrix: a command of 1 moves each
  motor's thrust by half its range).  For this airframe at hover a roll
  command of 1 is about 73 rad/s^2 and a yaw command of 1 about 13 rad/s^2:
  an SI rate gain K [rad/s^2 per rad/s] is ATC_RAT_RLL_P = K / 73.
pid_groups:
  ATC_RAT_RLL:
    description: roll body-rate PID
    unit_in: rad/s
    unit_out: "1"
    P: {default: 0.4, max: 10.0}
    I: {default: 0.8, max: 100.0}
    D: {default: 0.005, max: 1.0}
    IMAX: {default: 0.5, max: 1.0}
    FLTD: 20.0
  ATC_RAT_PIT:
    description: pitch body-rate PID
    unit_in: rad/s
    unit_out: "1"
    P: {default: 0.4, max: 10.0}
    I: {default: 0.8, max: 100.0}
    D: {default: 0.005, max: 1.0}
    IMAX: {default: 0.5, max: 1.0}
    FLTD: 20.0
  ATC_RAT_YAW:
    description: yaw body-rate PID
    unit_in: rad/s
    unit_out: "1"
    P: {default: 1.5, max: 10.0}
    I: {default: 0.2, max: 100.0}
    D: {default: 0.0, max: 1.0}
    IMAX: {default: 0.5, max: 1.0}
    FLTD: 20.0
params:
  ATC_ANG_RLL_P:
    {type: REAL32, default: 8.21274, min: 0.0, max: 100.0, unit: 1/s,
     description: "roll angle P gain, angle error [rad] to roll-rate target [rad/s]"}
  ATC_ANG_PIT_P:
    {type: REAL32, default: 8.21274, min: 0.0, max: 100.0, unit: 1/s,
     description: "pitch angle P gain, angle error [rad] to pitch-rate target [rad/s]"}
  ATC_ANG_YAW_P:
    {type: REAL32, default: 20, min: 0.0, max: 100.0, unit: 1/s,
     description: "heading P gain, yaw error [rad] (shortest way round) to yaw-rate target [rad/s]"}
  ATC_RATE_R_MAX:
    {type: REAL32, default: 360.0, min: 0.0, max: 1080.0, unit: deg/s,
     description: "roll-rate target limit, 0 = unlimited"}
  ATC_RATE_P_MAX:
    {type: REAL32, default: 360.0, min: 0.0, max: 1080.0, unit: deg/s,
     description: "pitch-rate target limit, 0 = unlimited"}
  ATC_RATE_Y_MAX:
    {type: REAL32, default: 0.0, min: 0.0, max: 1080.0, unit: deg/s,
     description: "yaw-rate target limit, 0 = unlimited (heading changes are then limited by ATC_SLEW_YAW)"}
  ATC_SLEW_YAW:
    {type: REAL32, default: 6000.0, min: 500.0, max: 18000.0, unit: cdeg/s,
     description: "yaw-rate limit of heading changes (the angle loop's correction; not a commanded yaw rate)"}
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
