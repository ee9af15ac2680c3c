group: COPTER
description: >
  Vehicle-level behaviour of the emulated ArduCopter: identity, arming, flight
  modes, landing and return to launch.  Names, units and defaults follow
  ArduCopter where it has the parameter.
params:
  SYSID_THISMAV:
    {type: INT16, default: 1, min: 1, max: 255, unit: "",
     description: "MAVLink system id of this vehicle (takes effect after a reboot)"}
  SYSID_MYGCS:
    {type: INT16, default: 255, min: 1, max: 255, unit: "",
     description: "MAVLink system id of the ground station: RC_CHANNELS_OVERRIDE and MANUAL_CONTROL are taken from it only, and with SYSID_ENFORCE everything else too"}
  SYSID_ENFORCE:
    {type: INT8, default: 0, min: 0, max: 1, unit: "",
     description: "1 = accept MAVLink only from SYSID_MYGCS and this vehicle's own system id (RADIO_STATUS excepted), as ArduPilot"}
  INITIAL_MODE:
    {type: INT8, default: 0, min: 0, max: 29, unit: "",
     description: "flight mode at boot; one that needs a position (GUIDED, LOITER, AUTO...) falls back to STABILIZE, as ArduCopter"}
  FLTMODE_CH:
    {type: INT8, default: 5, min: 0, max: 16, unit: "",
     description: "RC channel of the flight-mode switch (0 = none); a new position held 200 ms selects FLTMODE1-6"}
  FLTMODE1:
    {type: INT8, default: 0, min: 0, max: 29, unit: "",
     description: "flight mode at switch position 1 (PWM 0-1230)"}
  FLTMODE2:
    {type: INT8, default: 0, min: 0, max: 29, unit: "",
     description: "flight mode at switch position 2 (PWM 1231-1360)"}
  FLTMODE3:
    {type: INT8, default: 0, min: 0, max: 29, unit: "",
     description: "flight mode at switch position 3 (PWM 1361-1490)"}
  FLTMODE4:
    {type: INT8, default: 0, min: 0, max: 29, unit: "",
     description: "flight mode at switch position 4 (PWM 1491-1620)"}
  FLTMODE5:
    {type: INT8, default: 0, min: 0, max: 29, unit: "",
     description: "flight mode at switch position 5 (PWM 1621-1749)"}
  FLTMODE6:
    {type: INT8, default: 0, min: 0, max: 29, unit: "",
     description: "flight mode at switch position 6 (PWM 1750+)"}
  ACRO_RP_RATE:
    {type: REAL32, default: 360.0, min: 1.0, max: 1080.0, unit: deg/s,
     description: "ACRO: roll and pitch rate at full stick"}
  ACRO_Y_RATE:
    {type: REAL32, default: 202.5, min: 1.0, max: 1080.0, unit: deg/s,
     description: "ACRO: yaw rate at full stick"}
  ACRO_RP_EXPO:
    {type: REAL32, default: 0.3, min: -0.5, max: 0.95, unit: "",
     description: "ACRO: roll and pitch stick expo (0 linear)"}
  ACRO_Y_EXPO:
    {type: REAL32, default: 0.0, min: -0.5, max: 0.95, unit: "",
     description: "ACRO: yaw stick expo (0 linear)"}
  ACRO_TRAINER:
    {type: INT8, default: 2, min: 0, max: 2, unit: "",
     description: "ACRO trainer: 0 off, 1 automatic leveling with the sticks released, 2 leveling and lean limited to ANGLE_MAX"}
  ACRO_BAL_ROLL:
    {type: REAL32, default: 1.0, min: 0.0, max: 3.0, unit: 1/s,
     description: "ACRO trainer: rate at which roll returns to level"}
  ACRO_BAL_PITCH:
    {type: REAL32, default: 1.0, min: 0.0, max: 3.0, unit: 1/s,
     description: "ACRO trainer: rate at which pitch returns to level"}
  ACRO_THR_MID:
    {type: REAL32, default: 0.0, min: 0.0, max: 1.0, unit: "",
     description: "ACRO: throttle at mid stick, 0 = the hover throttle"}
  ARMING_CHECK:
    {type: INT32, default: 1, min: 0, max: 1, unit: "",
     description: "pre-arm checks: 1 = all enabled, 0 = none (arming is then always allowed)"}
  THROW_MOT_START:
    {type: INT8, default: 0, min: 0, max: 1, unit: "",
     description: "THROW mode: motors 0 stopped, 1 idling while waiting for the throw"}
  THROW_NEXTMODE:
    {type: INT8, default: 18, min: 0, max: 29, unit: "",
     description: "THROW mode: the mode once the throw is caught and holding (AUTO, GUIDED, RTL, LAND, BRAKE or LOITER; 18 = stay in THROW)"}
  THROW_TYPE:
    {type: INT8, default: 0, min: 0, max: 1, unit: "",
     description: "THROW mode: 0 thrown upwards, 1 dropped"}
  DISARM_DELAY:
    {type: INT8, default: 10, min: 0, max: 127, unit: s,
     description: "disarm after this long armed on the ground without flying, 0 = never"}
  SIM_EKF_DELAY:
    {type: REAL32, default: 0.0, min: 0.0, max: 120.0, unit: s,
     description: "simulated boot and EKF convergence time before the vehicle can arm"}
  WPNAV_ACCEL:
    {type: REAL32, default: 250.0, min: 50.0, max: 500.0, unit: cm/s^2,
     description: "horizontal acceleration of position-target paths"}
  WP_YAW_BEHAVIOR:
    {type: INT8, default: 2, min: 0, max: 3, unit: "",
     description: "yaw on position targets without a yaw: 0 never change, 1 face the target, 2 face the target except in RTL, 3 face the direction of travel"}
  GUID_TIMEOUT:
    {type: REAL32, default: 3.0, min: 0.1, max: 5.0, unit: s,
     description: "GUIDED: velocity, acceleration and attitude targets older than this stop the vehicle"}
  LAND_SPEED:
    {type: INT16, default: 50, min: 30, max: 200, unit: cm/s,
     description: "descent speed of the final stage of landing"}
  LAND_SPEED_HIGH:
    {type: INT16, default: 0, min: 0, max: 500, unit: cm/s,
     description: "descent speed above LAND_ALT_LOW, 0 = WPNAV_SPEED_DN"}
  LAND_ALT_LOW:
    {type: INT16, default: 1000, min: 100, max: 10000, unit: cm,
     description: "altitude below which landing slows to LAND_SPEED"}
  RTL_ALT:
    {type: INT32, default: 1500, min: 30, max: 300000, unit: cm,
     description: "RTL: altitude above home to return at (a higher vehicle keeps its altitude)"}
  RTL_ALT_FINAL:
    {type: INT16, default: 0, min: 0, max: 1000, unit: cm,
     description: "RTL: altitude to hold above home at the end, 0 = land"}
  RTL_LOIT_TIME:
    {type: INT32, default: 5000, min: 0, max: 60000, unit: ms,
     description: "RTL: time to hover above home before the final descent"}
  RTL_SPEED:
    {type: INT16, default: 0, min: 0, max: 2000, unit: cm/s,
     description: "RTL: horizontal return speed, 0 = WPNAV_SPEED"}
  CIRCLE_RADIUS:
    {type: REAL32, default: 1000.0, min: 0.0, max: 200000.0, unit: cm,
     description: "CIRCLE mode and NAV_LOITER_TURNS without a radius: circle radius, 0 = turn on the spot"}
  CIRCLE_RATE:
    {type: REAL32, default: 20.0, min: -90.0, max: 90.0, unit: deg/s,
     description: "CIRCLE: angular rate round the circle, positive clockwise seen from above"}
  BRAKE_DECEL:
    {type: REAL32, default: 750.0, min: 100.0, max: 2000.0, unit: cm/s^2,
     description: "BRAKE: deceleration used to stop"}
  BATT_CAPACITY:
    {type: INT32, default: 3300, min: 0, max: 100000, unit: mAh,
     description: "battery capacity, 0 = do not estimate the remaining charge"}
  BATT_CELLS:
    {type: INT8, default: 3, min: 1, max: 14, unit: "",
     description: "lithium cells in series (4.2 V full, 3.5 V empty each)"}
  BATT_LOW_VOLT:
    {type: REAL32, default: 10.5, min: 0.0, max: 100.0, unit: V,
     description: "battery failsafe: below this voltage for BATT_LOW_TIMER the battery is low, 0 = unused"}
  BATT_CRT_VOLT:
    {type: REAL32, default: 0.0, min: 0.0, max: 100.0, unit: V,
     description: "battery failsafe: below this voltage for BATT_LOW_TIMER the battery is critical, 0 = unused"}
  BATT_LOW_MAH:
    {type: REAL32, default: 0.0, min: 0.0, max: 100000.0, unit: mAh,
     description: "battery failsafe: less charge than this left is low, 0 = unused"}
  BATT_CRT_MAH:
    {type: REAL32, default: 0.0, min: 0.0, max: 100000.0, unit: mAh,
     description: "battery failsafe: less charge than this left is critical, 0 = unused"}
  BATT_LOW_TIMER:
    {type: INT8, default: 10, min: 0, max: 120, unit: s,
     description: "battery failsafe: how long the voltage must stay below a threshold (sag under load is not a failsafe)"}
  BATT_FS_LOW_ACT:
    {type: INT8, default: 0, min: 0, max: 7, unit: "",
     description: "on a low battery: 0 warn only, 1 LAND, 2 RTL, 3 SmartRTL or RTL, 4 SmartRTL or LAND, 5 terminate (disarm), 6 DO_LAND_START or RTL (as 2), 7 BRAKE or LAND"}
  BATT_FS_CRT_ACT:
    {type: INT8, default: 0, min: 0, max: 7, unit: "",
     description: "on a critical battery: as BATT_FS_LOW_ACT"}
  AUTO_OPTIONS:
    {type: INT32, default: 0, min: 0, max: 3, unit: "",
     description: "AUTO bitmask: 1 = allow arming in AUTO, 2 = start the mission without raising the throttle"}
  WPNAV_RADIUS:
    {type: REAL32, default: 200.0, min: 5.0, max: 1000.0, unit: cm,
     description: "waypoint acceptance radius when the mission item gives none"}
  RC_OVERRIDE_TIME:
    {type: REAL32, default: 3.0, min: 0.1, max: 120.0, unit: s,
     description: "an RC override not refreshed for this long is released"}
  FS_THR_ENABLE:
    {type: INT8, default: 1, min: 0, max: 7, unit: "",
     description: "RC (throttle) failsafe once RC has been seen: 0 off, 1 RTL, 2 continue in AUTO else RTL, 3 LAND, 4 SmartRTL or RTL, 5 SmartRTL or LAND, 6 RTL, 7 BRAKE or LAND"}
  FS_THR_VALUE:
    {type: INT16, default: 975, min: 910, max: 1100, unit: PWM,
     description: "throttle PWM below which the RC failsafe triggers"}
  PILOT_SPEED_UP:
    {type: INT16, default: 250, min: 50, max: 500, unit: cm/s,
     description: "ALT_HOLD, LOITER, POSHOLD: climb rate at full throttle"}
  PILOT_SPEED_DN:
    {type: INT16, default: 0, min: 0, max: 500, unit: cm/s,
     description: "ALT_HOLD, LOITER, POSHOLD: descent rate at zero throttle, 0 = PILOT_SPEED_UP"}
  PILOT_Y_RATE:
    {type: REAL32, default: 202.5, min: 1.0, max: 500.0, unit: deg/s,
     description: "yaw rate at full yaw stick"}
  THR_DZ:
    {type: INT16, default: 100, min: 0, max: 300, unit: PWM,
     description: "throttle dead zone around mid stick in ALT_HOLD, LOITER and POSHOLD"}
  LOIT_SPEED:
    {type: REAL32, default: 1250.0, min: 20.0, max: 3500.0, unit: cm/s,
     description: "LOITER: horizontal speed at full stick"}
  LOIT_ACC_MAX:
    {type: REAL32, default: 500.0, min: 100.0, max: 981.0, unit: cm/s^2,
     description: "LOITER: horizontal acceleration limit"}
  RCMAP_ROLL:
    {type: INT8, default: 1, min: 1, max: 8, unit: "", description: "RC channel of roll"}
  RCMAP_PITCH:
    {type: INT8, default: 2, min: 1, max: 8, unit: "", description: "RC channel of pitch"}
  RCMAP_THROTTLE:
    {type: INT8, default: 3, min: 1, max: 8, unit: "", description: "RC channel of throttle"}
  RCMAP_YAW:
    {type: INT8, default: 4, min: 1, max: 8, unit: "", description: "RC channel of yaw"}
