group: AUTOTUNE
description: >
  The AUTOTUNE mode (15), ArduCopter's AC_AutoTune_Multi names, units and
  defaults: which axes it tunes, how much bounce-back its rate twitches allow,
  the lowest rate D it may reach and the margin taken off the gains found.
params:
  AUTOTUNE_AXES:
    {type: INT8, default: 7, min: 0, max: 15, unit: "",
     description: "bitmask of the axes tuned: 1 roll, 2 pitch, 4 yaw (ArduCopter tunes its error filter; here its P and angle P), 8 yaw D"}
  AUTOTUNE_AGGR:
    {type: REAL32, default: 0.075, min: 0.0, max: 1.0, unit: "",
     description: "aggressiveness: the bounce-back of a twitch that sizes the rate D term (used within 0.05-0.2; 0.05-0.10 advised)"}
  AUTOTUNE_MIN_D:
    {type: REAL32, default: 0.0005, min: 0.0, max: 1.0, unit: "",
     description: "the lowest rate D the tune may set (0.0001-0.005 advised)"}
  AUTOTUNE_GMBK:
    {type: REAL32, default: 0.25, min: 0.0, max: 1.0, unit: "",
     description: "gain margin backoff: the fraction taken off the rate P and D found (after Rate P Up) and off the angle P (after Angle P Up, with AUTOTUNE_AGGR); used within 0-0.5"}
