group: SRTL
description: >
  SmartRTL (ArduCopter AP_SmartRTL names and defaults): the path flown since
  arming, kept for the SMART_RTL mode and the failsafe actions that use it.
params:
  SRTL_ACCURACY:
    {type: REAL32, default: 2.0, min: 0.0, max: 10.0, unit: m,
     description: "a point is kept each time the vehicle has moved this far; the clean-up merges points and cuts loops within it"}
  SRTL_POINTS:
    {type: INT16, default: 300, min: 0, max: 500, unit: "",
     description: "points kept at most (0: SmartRTL off); if the clean-up cannot make room, SmartRTL is deactivated for the flight"}
