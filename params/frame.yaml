group: FRAME
description: >
  The frame and its motors, as ArduCopter's FRAME_* and MOT_* (AP_MotorsMulticopter):
  the thrust curve and spin range that turn the mixer's per-motor thrust into
  an actuator output, and the hover throttle the altitude controller starts
  from (learned in flight, MOT_HOVER_LEARN).  The harness sets MOT_THST_HOVER
  and MOT_OMEGA_MAX from the airframe it flies, as a tuned vehicle would have them.
params:
  FRAME_CLASS:
    {type: INT8, default: 1, min: 1, max: 1, unit: "",
     description: "airframe class as ArduCopter numbers it (ground stations read it): 1 = quad, the only one simulated"}
  FRAME_TYPE:
    {type: INT8, default: 1, min: 0, max: 1, unit: "",
     description: "motor layout, 0 = plus (paper equations (10)-(13)), 1 = X (ArduCopter quad-X order)"}
  MOT_SPIN_ARM:
    {type: REAL32, default: 0.10, min: 0.0, max: 0.3, unit: "",
     description: "actuator output (0..1 of the PWM range) when armed on the ground"}
  MOT_SPIN_MIN:
    {type: REAL32, default: 0.15, min: 0.0, max: 0.5, unit: "",
     description: "lowest actuator output in flight: zero thrust maps here"}
  MOT_SPIN_MAX:
    {type: REAL32, default: 0.95, min: 0.5, max: 1.0, unit: "",
     description: "highest actuator output: full thrust maps here"}
  MOT_THST_EXPO:
    {type: REAL32, default: 0.65, min: -1.0, max: 1.0, unit: "",
     description: "thrust curve: 0 = thrust linear in the actuator output, 1 = quadratic (this emulator's rotors are quadratic in speed)"}
  MOT_THST_HOVER:
    {type: REAL32, default: 0.35, min: 0.125, max: 0.6875, unit: "",
     description: "throttle (0..1) that hovers; learned while hovering with MOT_HOVER_LEARN"}
  MOT_HOVER_LEARN:
    {type: INT8, default: 2, min: 0, max: 2, unit: "",
     description: "hover throttle learning: 0 off, 1 learn, 2 learn and save on disarm"}
  MOT_YAW_HEADROOM:
    {type: INT16, default: 200, min: 0, max: 500, unit: PWM,
     description: "yaw headroom the mixer keeps even when roll and pitch use the whole range"}
  MOT_PWM_MIN:
    {type: INT16, default: 1000, min: 800, max: 2200, unit: PWM,
     description: "PWM of actuator output 0 (SERVO_OUTPUT_RAW)"}
  MOT_PWM_MAX:
    {type: INT16, default: 2000, min: 800, max: 2200, unit: PWM,
     description: "PWM of actuator output 1 (SERVO_OUTPUT_RAW)"}
  MOT_OMEGA_MAX:
    {type: REAL32, default: 350.0, min: 1.0, max: 5000.0, unit: rad/s,
     description: "not in ArduCopter: this emulator's ESC calibration, the rotor speed commanded at actuator output 1"}
