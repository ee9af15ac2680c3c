group: AVD
description: >
  ADS-B avoidance (ArduPilot AP_Avoidance names, types and ArduCopter's
  defaults): every obstacle's closest approach within the time horizons, from
  both vehicles' positions and velocities; a threat within the warn distances
  is reported (COLLISION to every ground station), one within the fail
  distances triggers AVD_F_ACTION (AVOID_ADSB mode climbs, descends or moves
  away, or RTL, or LOITER) and AVD_F_RCVRY once it clears.  Off by default, as
  ArduCopter's.
params:
  AVD_ENABLE:
    {type: INT8, default: 0, min: 0, max: 1, unit: "",
     description: "1 = avoidance of the ADS-B traffic (ADSB_TYPE must hear it)"}
  AVD_F_ACTION:
    {type: INT8, default: 1, min: 0, max: 6, unit: "",
     description: "at a fail threat: 0 none, 1 report, 2 climb or descend, 3 move horizontally, 4 move perpendicularly in 3D, 5 RTL, 6 hover (LOITER)"}
  AVD_W_ACTION:
    {type: INT8, default: 1, min: 0, max: 1, unit: "",
     description: "at a warn threat: 0 none, 1 report"}
  AVD_F_RCVRY:
    {type: INT8, default: 2, min: 0, max: 3, unit: "",
     description: "once a fail threat clears (2 s later): 0 stay in AVOID_ADSB, 1 resume the previous mode, 2 RTL, 3 AUTO again if it was AUTO (else stay)"}
  AVD_OBS_MAX:
    {type: INT8, default: 20, min: 1, max: 127, unit: "",
     description: "obstacles tracked (read when avoidance starts)"}
  AVD_W_TIME:
    {type: INT8, default: 30, min: 0, max: 127, unit: s,
     description: "warn time horizon: velocities times this give the closest approach"}
  AVD_F_TIME:
    {type: INT8, default: 30, min: 0, max: 127, unit: s,
     description: "fail time horizon"}
  AVD_W_DIST_XY:
    {type: REAL32, default: 300.0, min: 0.0, max: 100000.0, unit: m,
     description: "a closest horizontal approach nearer than this is a warn threat"}
  AVD_F_DIST_XY:
    {type: INT16, default: 100, min: 0, max: 32767, unit: m,
     description: "a closest horizontal approach nearer than this is a fail threat"}
  AVD_W_DIST_Z:
    {type: REAL32, default: 300.0, min: 0.0, max: 100000.0, unit: m,
     description: "a threat is none when the closest vertical approach is farther than this"}
  AVD_F_DIST_Z:
    {type: INT16, default: 100, min: 0, max: 32767, unit: m,
     description: "a fail threat is only a warn threat when the closest vertical approach is farther than this"}
  AVD_F_ALT_MIN:
    {type: INT16, default: 0, min: 0, max: 32767, unit: m,
     description: "below this altitude AMSL a fail threat is only reported; 0 = no minimum"}
