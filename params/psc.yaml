group: PSC
description: >
  Position controller (ArduCopter AC_PosControl names).  Horizontal: position
  P -> velocity target -> velocity PID -> acceleration -> lean angles in the
  heading frame.  Vertical: position P -> climb-rate target -> velocity PID ->
  acceleration target -> acceleration PID -> thrust, with hover-thrust
  feed-forward (MDL_MASS * g) and tilt compensation.  SI units throughout.
pid_groups:
  PSC_VELXY:
    description: horizontal velocity PID (north and east alike)
    unit_in: m/s
    unit_out: m/s^2
    P: 3.0
    I: 1.0
    D: 0.0
    IMAX: {default: 3.0}
    FLTD: 5.0
  PSC_VELZ:
    description: vertical velocity PID
    unit_in: m/s
    unit_out: m/s^2
    P: 5.0
    I: 0.0
    D: 0.0
    IMAX: {default: 5.0}
    FLTD: 5.0
  PSC_ACCZ:
    description: vertical acceleration PID, on top of the feed-forward of the target
    unit_in: m/s^2
    unit_out: m/s^2
    P: 0.5
    I: 5.0
    D: 0.0
    IMAX: {default: 6.0}
    FLTD: 10.0
params:
  PSC_POSXY_P:
    {type: REAL32, default: 1.0, min: 0.0, max: 50.0, unit: 1/s,
     description: "horizontal position P gain, position error [m] to velocity target [m/s]"}
  PSC_POSZ_P:
    {type: REAL32, default: 2.0, min: 0.0, max: 50.0, unit: 1/s,
     description: "vertical position P gain, altitude error [m] to climb-rate target [m/s]"}
  PSC_ACCZ_FLTE:
    {type: REAL32, default: 20.0, min: 0.0, max: 200.0, unit: Hz,
     description: "low-pass cut-off of the measured vertical acceleration, 0 = unfiltered"}
  WPNAV_SPEED:
    {type: REAL32, default: 1000.0, min: 10.0, max: 2000.0, unit: cm/s,
     description: "horizontal speed limit of the position controller"}
  WPNAV_SPEED_UP:
    {type: REAL32, default: 250.0, min: 10.0, max: 1000.0, unit: cm/s,
     description: "climb-rate limit of the position controller"}
  WPNAV_SPEED_DN:
    {type: REAL32, default: 150.0, min: 10.0, max: 500.0, unit: cm/s,
     description: "descent-rate limit of the position controller"}
  WPNAV_ACCEL_Z:
    {type: REAL32, default: 500.0, min: 50.0, max: 2000.0, unit: cm/s^2,
     description: "limit of the vertical acceleration target of the position controller"}
