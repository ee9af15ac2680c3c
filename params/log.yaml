group: LOG
description: >
  Onboard logging (ArduPilot AP_Logger names and defaults): DataFlash .BIN logs
  in the working folder (logs/00000001.BIN ..., as ArduPilot SITL), listed and
  downloaded with LOG_REQUEST_LIST / LOG_REQUEST_DATA (MAVProxy's `log`,
  MAVSDK's log_files), opened by MAVExplorer and UAV Log Viewer.
params:
  LOG_BACKEND_TYPE:
    {type: INT8, default: 1, min: 0, max: 7, unit: "",
     description: "bitmask of log backends: 1 = file (the .BIN logs); 0 = no logging.  The MAVLink (2) and block (4) backends are not emulated"}
  LOG_BITMASK:
    {type: INT32, default: 176126, min: 0, max: 2147483647, unit: "",
     description: "what is logged at 10 Hz (ArduCopter's MASK_LOG_*): 2 ATT, 4 GPS, 16 CTUN, 32 POS, 64 RCIN, 128 IMU, 256 CMD, 512 BAT, 1024 RCOU; other bits are accepted and log nothing here"}
  LOG_DISARMED:
    {type: INT8, default: 0, min: 0, max: 1, unit: "",
     description: "1 = log while disarmed too (a log starts at boot); 0 = a log starts at the first arming and records events only while disarmed"}
  LOG_FILE_DSRMROT:
    {type: INT8, default: 0, min: 0, max: 1, unit: "",
     description: "1 = close the log at disarm, so each flight has its own log; 0 = one log per boot"}
