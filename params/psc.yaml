group: PSC
description: >
  Position controller (ArduCopter AC_PosControl names and units).  Horizontal:
  position P -> velocity target -> velocity PID (cm/s -> cm/s^2) ->
  acceleration -> lean angles in the heading frame.  Vertical: position P ->
  climb-rate target -> velocity PID (cm/s -> cm/s^2) -> acceleration target ->
  acceleration PID (cm/s^2 -> throttle x 1000) on top of the hover throttle
  MOT_THST_HOVER; the motors add the tilt compensation.
pid_groups:
  PSC_VELXY:
    description: horizontal velocity PID (north and east alike)
    unit_in: cm/s
    unit_out: cm/s^2
    P: 3.85031
    I: 1.28344
    D: 0.0
    IMAX: {default: 300.0}
    FLTD: 5.0
  PSC_VELZ:
    description: vertical velocity PID
    unit_in: cm/s
    unit_out: cm/s^2
    P: 8.35995
    I: 0.0
    D: 0.0
    IMAX: {default: 500.0}
    FLTD: 5.0
  PSC_ACCZ:
    description: vertical acceleration PID, output in thousandths of throttle on top of MOT_THST_HOVER
    unit_in: cm/s^2
    unit_out: "0.1 %"
    P: 0.959141
    I: 3.83656
    D: 0.0
    IMAX: {default: 800.0}
    FLTD: 10.0
params:
  PSC_POSXY_P:
    {type: REAL32, default: 1.38285, min: 0.0, max: 50.0, unit: 1/s,
     description: "horizontal position P gain, position error [m] to velocity target [m/s]"}
  PSC_POSZ_P:
    {type: REAL32, default: 2.42988, min: 0.0, max: 50.0, unit: 1/s,
     description: "vertical position P gain, altitude error [m] to climb-rate target [m/s]"}
  PSC_JERK_XY:
    {type: REAL32, default: 5.0, min: 1.0, max: 20.0, unit: m/s/s/s,
     description: "jerk limit of GUIDED's shaped position targets (AC_PosControl's input shaping, with WPNAV_ACCEL)"}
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
