group: ZIGZ
description: >
  ZigZag (ArduCopter's ModeZigZag names, units and defaults): the ZIGZAG mode (24)
  flies between two points stored with an RCn_OPTION 61 switch, and with
  ZIGZ_AUTO_ENABLE runs the pattern itself from an RCn_OPTION 83 switch.
params:
  ZIGZ_AUTO_ENABLE:
    {type: INT8, default: 0, min: 0, max: 1, unit: "",
     description: "1 = the ZigZag Auto switch (RCn_OPTION 83) runs the pattern: sideways, across, sideways, ..."}
  ZIGZ_WP_DELAY:
    {type: INT8, default: 0, min: 0, max: 127, unit: s,
     description: "wait this long at each destination before the next leg (or manual control)"}
  ZIGZ_SIDE_DIST:
    {type: REAL32, default: 4.0, min: 0.1, max: 100.0, unit: m,
     description: "the sideways step between lines"}
  ZIGZ_DIRECTION:
    {type: INT8, default: 0, min: 0, max: 3, unit: "",
     description: "the sideways step's direction relative to the heading: 0 forward, 1 right, 2 backward, 3 left"}
  ZIGZ_LINE_NUM:
    {type: INT16, default: 0, min: -1, max: 32767, unit: "",
     description: "lines flown by the automatic pattern: -1 until stopped, 0 one sideways step only"}
