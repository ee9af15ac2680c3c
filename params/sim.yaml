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
  SIM_GYR1_RND:
    {type: REAL32, default: 0.0, min: 0.0, max: 100.0, unit: deg/s,
     description: "gyro noise with the motors on, scaled by throttle (a floor of 0.04 deg/s always)"}
  SIM_ACC1_RND:
    {type: REAL32, default: 0.0, min: 0.0, max: 100.0, unit: m/s^2,
     description: "accelerometer vibration amplitude with the motors on (through SIM_VIB_FREQ / SIM_VIB_MOT_MAX; a floor of 0.01 m/s^2 noise always)"}
  SIM_ACC1_BIAS_X:
    {type: REAL32, default: 0.0, min: -10.0, max: 10.0, unit: m/s^2, description: "accelerometer bias, forward"}
  SIM_ACC1_BIAS_Y:
    {type: REAL32, default: 0.0, min: -10.0, max: 10.0, unit: m/s^2, description: "accelerometer bias, right"}
  SIM_ACC1_BIAS_Z:
    {type: REAL32, default: 0.0, min: -10.0, max: 10.0, unit: m/s^2, description: "accelerometer bias, down"}
  SIM_GYR1_BIAS_X:
    {type: REAL32, default: 0.0, min: -1.0, max: 1.0, unit: rad/s, description: "gyro bias, roll"}
  SIM_GYR1_BIAS_Y:
    {type: REAL32, default: 0.0, min: -1.0, max: 1.0, unit: rad/s, description: "gyro bias, pitch"}
  SIM_GYR1_BIAS_Z:
    {type: REAL32, default: 0.0, min: -1.0, max: 1.0, unit: rad/s, description: "gyro bias, yaw"}
  SIM_DRIFT_SPEED:
    {type: REAL32, default: 0.05, min: 0.0, max: 10.0, unit: deg/s/min,
     description: "gyro drift: the rate of change of a drift that ramps up and down"}
  SIM_DRIFT_TIME:
    {type: REAL32, default: 5.0, min: 0.0, max: 1000.0, unit: min,
     description: "gyro drift: one full cycle's duration"}
  SIM_INS_THR_MIN:
    {type: REAL32, default: 0.1, min: 0.0, max: 1.0, unit: "",
     description: "the throttle above which the motors' noise is added to the IMU"}
  SIM_VIB_FREQ_X:
    {type: REAL32, default: 0.0, min: 0.0, max: 1000.0, unit: Hz, description: "a fixed vibration applied to the IMU, forward"}
  SIM_VIB_FREQ_Y:
    {type: REAL32, default: 0.0, min: 0.0, max: 1000.0, unit: Hz, description: "a fixed vibration applied to the IMU, right"}
  SIM_VIB_FREQ_Z:
    {type: REAL32, default: 0.0, min: 0.0, max: 1000.0, unit: Hz, description: "a fixed vibration applied to the IMU, down"}
  SIM_VIB_MOT_MAX:
    {type: REAL32, default: 0.0, min: 0.0, max: 1000.0, unit: Hz,
     description: "non-zero: vibration at each motor's rotation frequency is added to the IMU"}
  SIM_VIB_MOT_MULT:
    {type: REAL32, default: 1.0, min: 0.0, max: 10.0, unit: "", description: "the motor vibration's amplitude relative to the IMU noise"}
  SIM_BARO_RND:
    {type: REAL32, default: 0.2, min: 0.0, max: 100.0, unit: m, description: "barometer noise, in height"}
  SIM_BARO_DRIFT:
    {type: REAL32, default: 0.0, min: -10.0, max: 10.0, unit: m/s, description: "barometer altitude drift rate"}
  SIM_BARO_DISABLE:
    {type: INT8, default: 0, min: 0, max: 1, unit: "", description: "1: the barometer gives no samples (its last pressure held)"}
  SIM_BARO_GLITCH:
    {type: REAL32, default: 0.0, min: -1000.0, max: 1000.0, unit: m, description: "a barometer glitch: this much height added"}
  SIM_BARO_FREEZE:
    {type: INT8, default: 0, min: 0, max: 1, unit: "", description: "1: the barometer reports the altitude it had when frozen"}
  SIM_BARO_WCF_FWD:
    {type: REAL32, default: 0.0, min: -1.0, max: 1.0, unit: "",
     description: "static pressure error coefficient, flying forward (AP_Baro_SITL: error = coefficient x 0.5 rho v^2 [Pa], v the airspeed along the axis)"}
  SIM_BARO_WCF_BAK:
    {type: REAL32, default: 0.0, min: -1.0, max: 1.0, unit: "", description: "the same, flying backward"}
  SIM_BARO_WCF_RGT:
    {type: REAL32, default: 0.0, min: -1.0, max: 1.0, unit: "", description: "the same, moving right"}
  SIM_BARO_WCF_LFT:
    {type: REAL32, default: 0.0, min: -1.0, max: 1.0, unit: "", description: "the same, moving left"}
  SIM_BARO_WCF_UP:
    {type: REAL32, default: 0.0, min: -1.0, max: 1.0, unit: "", description: "the same, descending (down along the body z axis)"}
  SIM_BARO_WCF_DN:
    {type: REAL32, default: 0.0, min: -1.0, max: 1.0, unit: "", description: "the same, climbing"}
  SIM_MAG_RND:
    {type: REAL32, default: 0.0, min: 0.0, max: 1000.0, unit: mGauss, description: "compass noise"}
  SIM_MAG1_OFS_X:
    {type: REAL32, default: 0.0, min: -1000.0, max: 1000.0, unit: mGauss, description: "compass offset, forward"}
  SIM_MAG1_OFS_Y:
    {type: REAL32, default: 0.0, min: -1000.0, max: 1000.0, unit: mGauss, description: "compass offset, right"}
  SIM_MAG1_OFS_Z:
    {type: REAL32, default: 0.0, min: -1000.0, max: 1000.0, unit: mGauss, description: "compass offset, down"}
  SIM_GPS1_ENABLE:
    {type: INT8, default: 1, min: 0, max: 1, unit: "", description: "the simulated GPS: 0 no fix (a GPS lost), 1 enabled"}
  SIM_GPS1_LAG_MS:
    {type: INT16, default: 100, min: 0, max: 1000, unit: ms, description: "the GPS's lag"}
  SIM_GPS1_HZ:
    {type: INT8, default: 5, min: 1, max: 50, unit: Hz, description: "the GPS's update rate"}
  SIM_GPS1_NUMSATS:
    {type: INT8, default: 10, min: 0, max: 50, unit: "", description: "satellites the GPS reports"}
  SIM_GPS1_GLTCH_X:
    {type: REAL32, default: 0.0, min: -1.0, max: 1.0, unit: deg, description: "GPS glitch: an offset of latitude"}
  SIM_GPS1_GLTCH_Y:
    {type: REAL32, default: 0.0, min: -1.0, max: 1.0, unit: deg, description: "GPS glitch: an offset of longitude"}
  SIM_GPS1_GLTCH_Z:
    {type: REAL32, default: 0.0, min: -1000.0, max: 1000.0, unit: m, description: "GPS glitch: an offset of altitude"}
  SIM_GPS1_NOISE:
    {type: REAL32, default: 0.0, min: 0.0, max: 100.0, unit: m, description: "amplitude of a slow sine error of the GPS altitude"}
  SIM_GPS1_LCKTIME:
    {type: INT16, default: 0, min: 0, max: 600, unit: s, description: "time from boot to the GPS's first fix"}
  SIM_GPS1_VERR_X:
    {type: REAL32, default: 0.0, min: 0.0, max: 10.0, unit: m/s, description: "GPS velocity error amplitude, north"}
  SIM_GPS1_VERR_Y:
    {type: REAL32, default: 0.0, min: 0.0, max: 10.0, unit: m/s, description: "GPS velocity error amplitude, east"}
  SIM_GPS1_VERR_Z:
    {type: REAL32, default: 0.0, min: 0.0, max: 10.0, unit: m/s, description: "GPS velocity error amplitude, down"}
  SIM_ENGINE_FAIL:
    {type: INT32, default: 0, min: 0, max: 15, unit: "",
     description: "bitmask of motors (bit 0 = motor 1) whose thrust and torque SIM_ENGINE_MUL scales"}
  SIM_ENGINE_MUL:
    {type: REAL32, default: 0.0, min: 0.0, max: 1.0, unit: "", description: "the failed motors' thrust factor"}
  SIM_BATT_VOLTAGE:
    {type: REAL32, default: 12.6, min: 0.0, max: 100.0, unit: V,
     description: "the simulated battery's full (resting) voltage; a change starts a charged battery"}
  SIM_BATT_CAP_AH:
    {type: REAL32, default: 0.0, min: 0.0, max: 1000.0, unit: Ah,
     description: "the simulated battery's capacity, 0 = unlimited (its voltage then only sags under load); a change starts a charged battery"}
  SIM_BATT_RESIST:
    {type: REAL32, default: 0.02, min: 0.0, max: 1.0, unit: ohm,
     description: "not in ArduPilot: the battery's internal resistance (its voltage sags under load)"}
  SIM_BATT_EFF:
    {type: REAL32, default: 0.6, min: 0.1, max: 1.0, unit: "",
     description: "not in ArduPilot: the motors' and ESCs' efficiency (the current the rotors' power draws)"}
  SIM_BATT_IDLE_W:
    {type: REAL32, default: 2.0, min: 0.0, max: 100.0, unit: W,
     description: "not in ArduPilot: the power the electronics draw with the motors stopped"}
