group: EKF
description: >
  The navigation filter the firmware flies on (ArduPilot's AHRS_*, EK3_*, GPS1_* and COMPASS_* names, units
  and defaults) and ArduCopter's reactions to it: the EKF failsafe (FS_EKF_*) and the crash check.
params:
  AHRS_EKF_TYPE:
    {type: INT8, default: 3, min: 0, max: 11, unit: "",
     description: "the estimate the firmware flies on: 10 the simulator's own state (ArduPilot SITL's SIM backend: perfect, for tests of everything but the estimator); any other value the navigation filter on the sensors (EKF3's role)"}
  EK3_ACC_P_NSE:
    {type: REAL32, default: 0.35, min: 0.01, max: 1.0, unit: m/s^2,
     description: "accelerometer noise of the filter's velocity prediction"}
  EK3_GYRO_P_NSE:
    {type: REAL32, default: 0.015, min: 0.0001, max: 0.1, unit: rad/s,
     description: "gyro noise of the filter's attitude prediction: how fast it lets the GPS's velocity correct the tilt"}
  EK3_GBIAS_P_NSE:
    {type: REAL32, default: 0.001, min: 0.00001, max: 0.001, unit: rad/s/s,
     description: "gyro bias process noise: how fast the filter lets the GPS's velocity correct its gyro bias estimate"}
  EK3_VELNE_M_NSE:
    {type: REAL32, default: 0.3, min: 0.05, max: 5.0, unit: m/s,
     description: "GPS horizontal velocity measurement noise"}
  EK3_VELD_M_NSE:
    {type: REAL32, default: 0.5, min: 0.05, max: 5.0, unit: m/s,
     description: "GPS vertical velocity measurement noise"}
  EK3_POSNE_M_NSE:
    {type: REAL32, default: 0.5, min: 0.1, max: 10.0, unit: m,
     description: "GPS horizontal position measurement noise"}
  EK3_ALT_M_NSE:
    {type: REAL32, default: 2.0, min: 0.1, max: 100.0, unit: m,
     description: "barometer height measurement noise"}
  EK3_VEL_I_GATE:
    {type: INT16, default: 500, min: 100, max: 1000, unit: "",
     description: "GPS velocity innovation gate, in hundredths of a standard deviation (500: 5 sigma)"}
  EK3_POS_I_GATE:
    {type: INT16, default: 500, min: 100, max: 1000, unit: "",
     description: "GPS position innovation gate, in hundredths of a standard deviation"}
  EK3_HGT_I_GATE:
    {type: INT16, default: 500, min: 100, max: 1000, unit: "",
     description: "height innovation gate, in hundredths of a standard deviation"}
  EK3_MAG_I_GATE:
    {type: INT16, default: 300, min: 100, max: 1000, unit: "",
     description: "compass innovation gate, in hundredths of a standard deviation"}
  EK3_MAG_M_NSE:
    {type: REAL32, default: 0.05, min: 0.01, max: 0.5, unit: gauss,
     description: "compass measurement noise"}
  EK3_GLITCH_RAD:
    {type: INT8, default: 25, min: 10, max: 100, unit: m,
     description: "a GPS position rejected by the innovation gate resets the estimate to the GPS once the estimate's uncertainty exceeds this radius (or after 7 s of rejection)"}
  EK3_TAU_OUTPUT:
    {type: INT8, default: 25, min: 10, max: 50, unit: cs,
     description: "time constant of the output the controllers fly on as it follows the filter's corrections (EKF3's output observer)"}
  EK3_NOAID_M_NSE:
    {type: REAL32, default: 10.0, min: 0.5, max: 50.0, unit: m,
     description: "the position noise assumed while no position source aids the filter (constant position mode)"}
  GPS1_DELAY_MS:
    {type: INT16, default: 0, min: 0, max: 250, unit: ms,
     description: "the GPS's lag the filter compensates; 0 = the receiver's own (100 ms, the simulated receiver's)"}
  GPS_HDOP_GOOD:
    {type: INT16, default: 140, min: 100, max: 900, unit: "",
     description: "pre-arm: the highest HDOP (x100) a mode needing the GPS arms with"}
  COMPASS_DEC:
    {type: REAL32, default: 0.0, min: -3.142, max: 3.142, unit: rad,
     description: "the declination the heading is referred to (set from the World Magnetic Model at the origin when COMPASS_AUTODEC is 1)"}
  COMPASS_AUTODEC:
    {type: INT8, default: 1, min: 0, max: 1, unit: "",
     description: "1: the declination from the World Magnetic Model at the EKF origin; 0: COMPASS_DEC as set"}
  FS_EKF_ACTION:
    {type: INT8, default: 1, min: 0, max: 3, unit: "",
     description: "EKF failsafe: 0 report only, 1 LAND if the mode needs a position, 2 ALT_HOLD if it does, 3 LAND from every mode"}
  FS_EKF_THRESH:
    {type: REAL32, default: 0.8, min: 0.0, max: 1.0, unit: "",
     description: "EKF failsafe: the variance (normalised innovation) threshold; 0 disables the check"}
  FS_CRASH_CHECK:
    {type: INT8, default: 1, min: 0, max: 1, unit: "",
     description: "crash check: disarm after 2 s with the attitude 30 degrees from its target, not accelerating, not landed"}
