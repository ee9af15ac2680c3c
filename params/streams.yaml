group: SR
description: >
  Telemetry stream rates per MAVLink channel, ArduPilot's SRn_* groups (n =
  channel: the endpoints in the order they are listed at start-up, the last
  group serving any further channel).  Rates are in Hz of simulated time and
  apply when a channel opens; REQUEST_DATA_STREAM and SET_MESSAGE_INTERVAL
  change them for that channel only.
params:
  SR0_RAW_SENS:
    {type: INT16, default: 2, min: 0, max: 400, unit: Hz,
     description: "channel 0 stream rate of RAW_IMU, SCALED_PRESSURE"}
  SR0_EXT_STAT:
    {type: INT16, default: 2, min: 0, max: 400, unit: Hz,
     description: "channel 0 stream rate of SYS_STATUS, EXTENDED_SYS_STATE, GPS_RAW_INT, NAV_CONTROLLER_OUTPUT, POWER_STATUS, MEMINFO"}
  SR0_RC_CHAN:
    {type: INT16, default: 2, min: 0, max: 400, unit: Hz,
     description: "channel 0 stream rate of SERVO_OUTPUT_RAW"}
  SR0_RAW_CTRL:
    {type: INT16, default: 0, min: 0, max: 400, unit: Hz,
     description: "channel 0 stream rate of no messages (kept for ArduPilot compatibility)"}
  SR0_POSITION:
    {type: INT16, default: 4, min: 0, max: 400, unit: Hz,
     description: "channel 0 stream rate of GLOBAL_POSITION_INT, LOCAL_POSITION_NED, POSITION_TARGET_LOCAL_NED"}
  SR0_EXTRA1:
    {type: INT16, default: 4, min: 0, max: 400, unit: Hz,
     description: "channel 0 stream rate of ATTITUDE, ATTITUDE_QUATERNION"}
  SR0_EXTRA2:
    {type: INT16, default: 4, min: 0, max: 400, unit: Hz,
     description: "channel 0 stream rate of VFR_HUD"}
  SR0_EXTRA3:
    {type: INT16, default: 1, min: 0, max: 400, unit: Hz,
     description: "channel 0 stream rate of SYSTEM_TIME, BATTERY_STATUS, EKF_STATUS_REPORT, VIBRATION, HOME_POSITION, TERRAIN_REPORT, AHRS2, SIMSTATE"}
  SR0_PARAMS:
    {type: INT16, default: 10, min: 0, max: 400, unit: Hz,
     description: "channel 0 stream rate of PARAM_VALUE (kept for ArduPilot compatibility; parameter lists are paced separately)"}
  SR0_ADSB:
    {type: INT16, default: 0, min: 0, max: 400, unit: Hz,
     description: "channel 0 stream rate of no messages (kept for ArduPilot compatibility)"}
  SR1_RAW_SENS:
    {type: INT16, default: 2, min: 0, max: 400, unit: Hz,
     description: "channel 1 stream rate of RAW_IMU, SCALED_PRESSURE"}
  SR1_EXT_STAT:
    {type: INT16, default: 2, min: 0, max: 400, unit: Hz,
     description: "channel 1 stream rate of SYS_STATUS, EXTENDED_SYS_STATE, GPS_RAW_INT, NAV_CONTROLLER_OUTPUT, POWER_STATUS, MEMINFO"}
  SR1_RC_CHAN:
    {type: INT16, default: 2, min: 0, max: 400, unit: Hz,
     description: "channel 1 stream rate of SERVO_OUTPUT_RAW"}
  SR1_RAW_CTRL:
    {type: INT16, default: 0, min: 0, max: 400, unit: Hz,
     description: "channel 1 stream rate of no messages (kept for ArduPilot compatibility)"}
  SR1_POSITION:
    {type: INT16, default: 4, min: 0, max: 400, unit: Hz,
     description: "channel 1 stream rate of GLOBAL_POSITION_INT, LOCAL_POSITION_NED, POSITION_TARGET_LOCAL_NED"}
  SR1_EXTRA1:
    {type: INT16, default: 4, min: 0, max: 400, unit: Hz,
     description: "channel 1 stream rate of ATTITUDE, ATTITUDE_QUATERNION"}
  SR1_EXTRA2:
    {type: INT16, default: 4, min: 0, max: 400, unit: Hz,
     description: "channel 1 stream rate of VFR_HUD"}
  SR1_EXTRA3:
    {type: INT16, default: 1, min: 0, max: 400, unit: Hz,
     description: "channel 1 stream rate of SYSTEM_TIME, BATTERY_STATUS, EKF_STATUS_REPORT, VIBRATION, HOME_POSITION, TERRAIN_REPORT, AHRS2, SIMSTATE"}
  SR1_PARAMS:
    {type: INT16, default: 10, min: 0, max: 400, unit: Hz,
     description: "channel 1 stream rate of PARAM_VALUE (kept for ArduPilot compatibility; parameter lists are paced separately)"}
  SR1_ADSB:
    {type: INT16, default: 0, min: 0, max: 400, unit: Hz,
     description: "channel 1 stream rate of no messages (kept for ArduPilot compatibility)"}
  SR2_RAW_SENS:
    {type: INT16, default: 2, min: 0, max: 400, unit: Hz,
     description: "channel 2 stream rate of RAW_IMU, SCALED_PRESSURE"}
  SR2_EXT_STAT:
    {type: INT16, default: 2, min: 0, max: 400, unit: Hz,
     description: "channel 2 stream rate of SYS_STATUS, EXTENDED_SYS_STATE, GPS_RAW_INT, NAV_CONTROLLER_OUTPUT, POWER_STATUS, MEMINFO"}
  SR2_RC_CHAN:
    {type: INT16, default: 2, min: 0, max: 400, unit: Hz,
     description: "channel 2 stream rate of SERVO_OUTPUT_RAW"}
  SR2_RAW_CTRL:
    {type: INT16, default: 0, min: 0, max: 400, unit: Hz,
     description: "channel 2 stream rate of no messages (kept for ArduPilot compatibility)"}
  SR2_POSITION:
    {type: INT16, default: 4, min: 0, max: 400, unit: Hz,
     description: "channel 2 stream rate of GLOBAL_POSITION_INT, LOCAL_POSITION_NED, POSITION_TARGET_LOCAL_NED"}
  SR2_EXTRA1:
    {type: INT16, default: 4, min: 0, max: 400, unit: Hz,
     description: "channel 2 stream rate of ATTITUDE, ATTITUDE_QUATERNION"}
  SR2_EXTRA2:
    {type: INT16, default: 4, min: 0, max: 400, unit: Hz,
     description: "channel 2 stream rate of VFR_HUD"}
  SR2_EXTRA3:
    {type: INT16, default: 1, min: 0, max: 400, unit: Hz,
     description: "channel 2 stream rate of SYSTEM_TIME, BATTERY_STATUS, EKF_STATUS_REPORT, VIBRATION, HOME_POSITION, TERRAIN_REPORT, AHRS2, SIMSTATE"}
  SR2_PARAMS:
    {type: INT16, default: 10, min: 0, max: 400, unit: Hz,
     description: "channel 2 stream rate of PARAM_VALUE (kept for ArduPilot compatibility; parameter lists are paced separately)"}
  SR2_ADSB:
    {type: INT16, default: 0, min: 0, max: 400, unit: Hz,
     description: "channel 2 stream rate of no messages (kept for ArduPilot compatibility)"}
  SR3_RAW_SENS:
    {type: INT16, default: 2, min: 0, max: 400, unit: Hz,
     description: "channel 3 stream rate of RAW_IMU, SCALED_PRESSURE"}
  SR3_EXT_STAT:
    {type: INT16, default: 2, min: 0, max: 400, unit: Hz,
     description: "channel 3 stream rate of SYS_STATUS, EXTENDED_SYS_STATE, GPS_RAW_INT, NAV_CONTROLLER_OUTPUT, POWER_STATUS, MEMINFO"}
  SR3_RC_CHAN:
    {type: INT16, default: 2, min: 0, max: 400, unit: Hz,
     description: "channel 3 stream rate of SERVO_OUTPUT_RAW"}
  SR3_RAW_CTRL:
    {type: INT16, default: 0, min: 0, max: 400, unit: Hz,
     description: "channel 3 stream rate of no messages (kept for ArduPilot compatibility)"}
  SR3_POSITION:
    {type: INT16, default: 4, min: 0, max: 400, unit: Hz,
     description: "channel 3 stream rate of GLOBAL_POSITION_INT, LOCAL_POSITION_NED, POSITION_TARGET_LOCAL_NED"}
  SR3_EXTRA1:
    {type: INT16, default: 4, min: 0, max: 400, unit: Hz,
     description: "channel 3 stream rate of ATTITUDE, ATTITUDE_QUATERNION"}
  SR3_EXTRA2:
    {type: INT16, default: 4, min: 0, max: 400, unit: Hz,
     description: "channel 3 stream rate of VFR_HUD"}
  SR3_EXTRA3:
    {type: INT16, default: 1, min: 0, max: 400, unit: Hz,
     description: "channel 3 stream rate of SYSTEM_TIME, BATTERY_STATUS, EKF_STATUS_REPORT, VIBRATION, HOME_POSITION, TERRAIN_REPORT, AHRS2, SIMSTATE"}
  SR3_PARAMS:
    {type: INT16, default: 10, min: 0, max: 400, unit: Hz,
     description: "channel 3 stream rate of PARAM_VALUE (kept for ArduPilot compatibility; parameter lists are paced separately)"}
  SR3_ADSB:
    {type: INT16, default: 0, min: 0, max: 400, unit: Hz,
     description: "channel 3 stream rate of no messages (kept for ArduPilot compatibility)"}
