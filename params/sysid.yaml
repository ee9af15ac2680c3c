group: SID
description: >
  System identification (ArduCopter's ModeSystemId names, units and defaults):
  the SYSTEMID mode (25) adds a logarithmic chirp to one axis while the pilot
  flies as in STABILIZE; the SIDS and SIDD log records hold the test.
params:
  SID_AXIS:
    {type: INT8, default: 0, min: 0, max: 13, unit: "",
     description: "axis excited: 0 none (SYSTEMID refused), 1-3 input roll/pitch angle, yaw rate, 4-6 the same without feed-forward (recovery), 7-9 body rate roll/pitch/yaw, 10-12 mixer roll/pitch/yaw, 13 mixer throttle"}
  SID_MAGNITUDE:
    {type: REAL32, default: 15.0, min: 0.0, max: 1000.0, unit: "",
     description: "chirp amplitude: deg for angle axes, deg/s for rate axes, 0-1 for mixer outputs"}
  SID_F_START_HZ:
    {type: REAL32, default: 0.5, min: 0.0, max: 100.0, unit: Hz,
     description: "chirp frequency at the start (two full cycles at it first)"}
  SID_F_STOP_HZ:
    {type: REAL32, default: 40.0, min: 0.0, max: 100.0, unit: Hz,
     description: "chirp frequency at the end"}
  SID_T_FADE_IN:
    {type: REAL32, default: 15.0, min: 0.0, max: 20.0, unit: s,
     description: "time to reach the full amplitude"}
  SID_T_REC:
    {type: REAL32, default: 70.0, min: 0.0, max: 255.0, unit: s,
     description: "length of the sweep"}
  SID_T_FADE_OUT:
    {type: REAL32, default: 2.0, min: 0.0, max: 5.0, unit: s,
     description: "time to fade back to zero at the end of the sweep"}
