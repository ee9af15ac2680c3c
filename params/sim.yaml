group: SIM
description: >
  The simulated world (ArduPilot SITL's SIM_* names): read by the simulator,
  not by the firmware, and settable over MAVLink like any parameter so that a
  script can change the weather in flight.
params:
  SIM_WIND_SPD:
    {type: REAL32, default: 0.0, min: 0.0, max: 50.0, unit: m/s,
     description: "steady wind speed"}
  SIM_WIND_DIR:
    {type: REAL32, default: 180.0, min: 0.0, max: 360.0, unit: deg,
     description: "direction the wind blows from (180: from the south, towards the north)"}
  SIM_WIND_TURB:
    {type: REAL32, default: 0.0, min: 0.0, max: 10.0, unit: m/s,
     description: "gust strength: standard deviation of the turbulence on each horizontal axis (half vertically), 2 s correlation time"}
  SIM_RC_FAIL:
    {type: INT8, default: 0, min: 0, max: 2, unit: "",
     description: "simulated RC receiver: 0 normal (sticks centred, throttle low), 1 no pulses (transmitter lost), 2 all channels neutral (1500)"}
  SIM_SHOVE_X:
    {type: REAL32, default: 0.0, min: -1000.0, max: 1000.0, unit: m/s^2,
     description: "a push (a hand throwing the vehicle): acceleration forward, body frame, for SIM_SHOVE_TIME"}
  SIM_SHOVE_Y:
    {type: REAL32, default: 0.0, min: -1000.0, max: 1000.0, unit: m/s^2,
     description: "the push's acceleration to the right, body frame"}
  SIM_SHOVE_Z:
    {type: REAL32, default: 0.0, min: -1000.0, max: 1000.0, unit: m/s^2,
     description: "the push's acceleration down, body frame (negative: up; ArduPilot's autotest throws with -30)"}
  SIM_SHOVE_TIME:
    {type: INT32, default: 0, min: 0, max: 100000, unit: ms,
     description: "setting it starts the push for this long; it returns to 0 when the push ends, as ArduPilot SITL"}
