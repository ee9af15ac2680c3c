group: FENCE
description: >
  Geofence (ArduCopter AC_Fence names, units and defaults): a maximum and a
  minimum altitude above home, a circle around home, and the inclusion and
  exclusion polygons and circles uploaded with the mission protocol (mission
  type FENCE).  A breach while armed triggers FENCE_ACTION; a pilot or ground
  station mode change during a breach gives 10 s to recover by hand.
params:
  FENCE_ENABLE:
    {type: INT8, default: 0, min: 0, max: 1, unit: "",
     description: "fence master switch: 0 disabled, 1 enabled (MAV_CMD_DO_FENCE_ENABLE sets it too)"}
  FENCE_TYPE:
    {type: INT8, default: 7, min: 0, max: 15, unit: "",
     description: "enabled fence kinds, a bitmask: 1 maximum altitude, 2 circle around home, 4 uploaded polygons and circles, 8 minimum altitude"}
  FENCE_ACTION:
    {type: INT8, default: 1, min: 0, max: 5, unit: "",
     description: "on a breach: 0 report only, 1 RTL or LAND, 2 always LAND, 3 SmartRTL or RTL or LAND, 4 BRAKE or LAND, 5 SmartRTL or LAND"}
  FENCE_ALT_MAX:
    {type: REAL32, default: 100.0, min: 10.0, max: 1000.0, unit: m,
     description: "maximum altitude above home"}
  FENCE_ALT_MIN:
    {type: REAL32, default: -10.0, min: -100.0, max: 100.0, unit: m,
     description: "minimum altitude above home (with FENCE_TYPE bit 8)"}
  FENCE_RADIUS:
    {type: REAL32, default: 300.0, min: 30.0, max: 10000.0, unit: m,
     description: "radius of the circle fence around home"}
  FENCE_MARGIN:
    {type: REAL32, default: 2.0, min: 1.0, max: 10.0, unit: m,
     description: "distance to keep from the fence (pre-arm checks it against the fence's size)"}
  FENCE_TOTAL:
    {type: INT8, default: 0, min: 0, max: 127, unit: "",
     description: "points of the legacy FENCE_POINT protocol: the return point, the inclusion polygon's vertices and its closing point (uploads set it to their vertices and circles plus 2, 0 below 3); set to 0, it clears the fence"}
