group: RALLY
description: >
  Rally points (ArduCopter AP_Rally names and defaults): RTL returns to the
  nearest uploaded rally point (mission type RALLY) instead of home when it is
  closer than home, and lands there.
params:
  RALLY_LIMIT_KM:
    {type: REAL32, default: 0.3, min: 0.0, max: 1000.0, unit: km,
     description: "rally points farther than this from home are not used; 0 = no limit"}
  RALLY_INCL_HOME:
    {type: INT8, default: 1, min: 0, max: 1, unit: "",
     description: "1: RTL goes home when home is closer than every rally point; 0: always to the nearest rally point"}
  RALLY_TOTAL:
    {type: INT8, default: 0, min: 0, max: 127, unit: "",
     description: "rally points stored (AP_Rally): follows the mission protocol's uploads; set, it truncates the rally points or adds unset ones for RALLY_POINT to write"}
