group: FOLL
description: >
  Follow (ArduPilot AP_Follow names, units and defaults): the FOLLOW mode (23)
  flies after another MAVLink vehicle, whose GLOBAL_POSITION_INT or
  FOLLOW_TARGET it hears on any link.
params:
  FOLL_ENABLE:
    {type: INT8, default: 0, min: 0, max: 1, unit: "",
     description: "1 = follow enabled (FOLLOW refuses entry with 'Set FOLL_ENABLE = 1' otherwise)"}
  FOLL_SYSID:
    {type: INT16, default: 0, min: 0, max: 255, unit: "",
     description: "system id of the vehicle to follow; 0 = the first one heard (forgotten 10 s after it goes quiet)"}
  FOLL_DIST_MAX:
    {type: REAL32, default: 100.0, min: 0.0, max: 1000.0, unit: m,
     description: "a lead farther than this is ignored (the vehicle holds); 0 = no limit"}
  FOLL_OFS_TYPE:
    {type: INT8, default: 0, min: 0, max: 1, unit: "",
     description: "0 = offsets north-east-down, 1 = relative to the lead's heading"}
  FOLL_OFS_X:
    {type: REAL32, default: 0.0, min: -100.0, max: 100.0, unit: m,
     description: "offset north (or forward) of the lead; all three 0 = the offset when following starts, kept until FOLLOW is left"}
  FOLL_OFS_Y:
    {type: REAL32, default: 0.0, min: -100.0, max: 100.0, unit: m,
     description: "offset east (or right) of the lead"}
  FOLL_OFS_Z:
    {type: REAL32, default: 0.0, min: -100.0, max: 100.0, unit: m,
     description: "offset down from the lead"}
  FOLL_YAW_BEHAVE:
    {type: INT8, default: 1, min: 0, max: 3, unit: "",
     description: "heading: 0 none, 1 face the lead, 2 the lead's heading, 3 the direction of flight"}
  FOLL_POS_P:
    {type: REAL32, default: 0.1, min: 0.0, max: 10.0, unit: 1/s,
     description: "position error gain: desired speed = lead's velocity + FOLL_POS_P x (distance to the offset point)"}
  FOLL_ALT_TYPE:
    {type: INT8, default: 1, min: 0, max: 1, unit: "",
     description: "the lead's altitude: 0 absolute (AMSL), 1 relative to home"}
