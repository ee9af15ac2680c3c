group: RC
description: >
  Calibration of RC channels 1-8 (ArduPilot's RCn_MIN, RCn_TRIM, RCn_MAX,
  RCn_DZ), used to read RC_CHANNELS_OVERRIDE and MANUAL_CONTROL input.
params:
  RC1_MIN:
    {type: INT16, default: 1100, min: 800, max: 2200, unit: PWM, description: "RC channel 1 minimum"}
  RC1_TRIM:
    {type: INT16, default: 1500, min: 800, max: 2200, unit: PWM, description: "RC channel 1 centre (trim)"}
  RC1_MAX:
    {type: INT16, default: 1900, min: 800, max: 2200, unit: PWM, description: "RC channel 1 maximum"}
  RC1_DZ:
    {type: INT16, default: 20, min: 0, max: 200, unit: PWM, description: "RC channel 1 dead zone around trim"}
  RC2_MIN:
    {type: INT16, default: 1100, min: 800, max: 2200, unit: PWM, description: "RC channel 2 minimum"}
  RC2_TRIM:
    {type: INT16, default: 1500, min: 800, max: 2200, unit: PWM, description: "RC channel 2 centre (trim)"}
  RC2_MAX:
    {type: INT16, default: 1900, min: 800, max: 2200, unit: PWM, description: "RC channel 2 maximum"}
  RC2_DZ:
    {type: INT16, default: 20, min: 0, max: 200, unit: PWM, description: "RC channel 2 dead zone around trim"}
  RC3_MIN:
    {type: INT16, default: 1100, min: 800, max: 2200, unit: PWM, description: "RC channel 3 minimum"}
  RC3_TRIM:
    {type: INT16, default: 1500, min: 800, max: 2200, unit: PWM, description: "RC channel 3 centre (trim)"}
  RC3_MAX:
    {type: INT16, default: 1900, min: 800, max: 2200, unit: PWM, description: "RC channel 3 maximum"}
  RC3_DZ:
    {type: INT16, default: 30, min: 0, max: 200, unit: PWM, description: "RC channel 3 dead zone around trim"}
  RC4_MIN:
    {type: INT16, default: 1100, min: 800, max: 2200, unit: PWM, description: "RC channel 4 minimum"}
  RC4_TRIM:
    {type: INT16, default: 1500, min: 800, max: 2200, unit: PWM, description: "RC channel 4 centre (trim)"}
  RC4_MAX:
    {type: INT16, default: 1900, min: 800, max: 2200, unit: PWM, description: "RC channel 4 maximum"}
  RC4_DZ:
    {type: INT16, default: 20, min: 0, max: 200, unit: PWM, description: "RC channel 4 dead zone around trim"}
  RC5_MIN:
    {type: INT16, default: 1100, min: 800, max: 2200, unit: PWM, description: "RC channel 5 minimum"}
  RC5_TRIM:
    {type: INT16, default: 1500, min: 800, max: 2200, unit: PWM, description: "RC channel 5 centre (trim)"}
  RC5_MAX:
    {type: INT16, default: 1900, min: 800, max: 2200, unit: PWM, description: "RC channel 5 maximum"}
  RC5_DZ:
    {type: INT16, default: 20, min: 0, max: 200, unit: PWM, description: "RC channel 5 dead zone around trim"}
  RC6_MIN:
    {type: INT16, default: 1100, min: 800, max: 2200, unit: PWM, description: "RC channel 6 minimum"}
  RC6_TRIM:
    {type: INT16, default: 1500, min: 800, max: 2200, unit: PWM, description: "RC channel 6 centre (trim)"}
  RC6_MAX:
    {type: INT16, default: 1900, min: 800, max: 2200, unit: PWM, description: "RC channel 6 maximum"}
  RC6_DZ:
    {type: INT16, default: 20, min: 0, max: 200, unit: PWM, description: "RC channel 6 dead zone around trim"}
  RC7_MIN:
    {type: INT16, default: 1100, min: 800, max: 2200, unit: PWM, description: "RC channel 7 minimum"}
  RC7_TRIM:
    {type: INT16, default: 1500, min: 800, max: 2200, unit: PWM, description: "RC channel 7 centre (trim)"}
  RC7_MAX:
    {type: INT16, default: 1900, min: 800, max: 2200, unit: PWM, description: "RC channel 7 maximum"}
  RC7_DZ:
    {type: INT16, default: 20, min: 0, max: 200, unit: PWM, description: "RC channel 7 dead zone around trim"}
  RC8_MIN:
    {type: INT16, default: 1100, min: 800, max: 2200, unit: PWM, description: "RC channel 8 minimum"}
  RC8_TRIM:
    {type: INT16, default: 1500, min: 800, max: 2200, unit: PWM, description: "RC channel 8 centre (trim)"}
  RC8_MAX:
    {type: INT16, default: 1900, min: 800, max: 2200, unit: PWM, description: "RC channel 8 maximum"}
  RC8_DZ:
    {type: INT16, default: 20, min: 0, max: 200, unit: PWM, description: "RC channel 8 dead zone around trim"}
  RC1_OPTION:
    {type: INT16, default: 0, min: 0, max: 400, unit: "", description: "RC channel 1 auxiliary function (ArduPilot's RCn_OPTION numbers; the protocol page's RC input lists those emulated): acted on when its switch moves to low (< 1200), middle or high (> 1800) and stays 200 ms"}
  RC2_OPTION:
    {type: INT16, default: 0, min: 0, max: 400, unit: "", description: "RC channel 2 auxiliary function (ArduPilot's RCn_OPTION numbers; the protocol page's RC input lists those emulated): acted on when its switch moves to low (< 1200), middle or high (> 1800) and stays 200 ms"}
  RC3_OPTION:
    {type: INT16, default: 0, min: 0, max: 400, unit: "", description: "RC channel 3 auxiliary function (ArduPilot's RCn_OPTION numbers; the protocol page's RC input lists those emulated): acted on when its switch moves to low (< 1200), middle or high (> 1800) and stays 200 ms"}
  RC4_OPTION:
    {type: INT16, default: 0, min: 0, max: 400, unit: "", description: "RC channel 4 auxiliary function (ArduPilot's RCn_OPTION numbers; the protocol page's RC input lists those emulated): acted on when its switch moves to low (< 1200), middle or high (> 1800) and stays 200 ms"}
  RC5_OPTION:
    {type: INT16, default: 0, min: 0, max: 400, unit: "", description: "RC channel 5 auxiliary function (ArduPilot's RCn_OPTION numbers; the protocol page's RC input lists those emulated): acted on when its switch moves to low (< 1200), middle or high (> 1800) and stays 200 ms"}
  RC6_OPTION:
    {type: INT16, default: 0, min: 0, max: 400, unit: "", description: "RC channel 6 auxiliary function (ArduPilot's RCn_OPTION numbers; the protocol page's RC input lists those emulated): acted on when its switch moves to low (< 1200), middle or high (> 1800) and stays 200 ms"}
  RC7_OPTION:
    {type: INT16, default: 0, min: 0, max: 400, unit: "", description: "RC channel 7 auxiliary function (ArduPilot's RCn_OPTION numbers; the protocol page's RC input lists those emulated): acted on when its switch moves to low (< 1200), middle or high (> 1800) and stays 200 ms"}
  RC8_OPTION:
    {type: INT16, default: 0, min: 0, max: 400, unit: "", description: "RC channel 8 auxiliary function (ArduPilot's RCn_OPTION numbers; the protocol page's RC input lists those emulated): acted on when its switch moves to low (< 1200), middle or high (> 1800) and stays 200 ms"}
  RC9_OPTION:
    {type: INT16, default: 0, min: 0, max: 400, unit: "", description: "RC channel 9 auxiliary function (ArduPilot's RCn_OPTION numbers; the protocol page's RC input lists those emulated): acted on when its switch moves to low (< 1200), middle or high (> 1800) and stays 200 ms"}
  RC10_OPTION:
    {type: INT16, default: 0, min: 0, max: 400, unit: "", description: "RC channel 10 auxiliary function (ArduPilot's RCn_OPTION numbers; the protocol page's RC input lists those emulated): acted on when its switch moves to low (< 1200), middle or high (> 1800) and stays 200 ms"}
  RC11_OPTION:
    {type: INT16, default: 0, min: 0, max: 400, unit: "", description: "RC channel 11 auxiliary function (ArduPilot's RCn_OPTION numbers; the protocol page's RC input lists those emulated): acted on when its switch moves to low (< 1200), middle or high (> 1800) and stays 200 ms"}
  RC12_OPTION:
    {type: INT16, default: 0, min: 0, max: 400, unit: "", description: "RC channel 12 auxiliary function (ArduPilot's RCn_OPTION numbers; the protocol page's RC input lists those emulated): acted on when its switch moves to low (< 1200), middle or high (> 1800) and stays 200 ms"}
  RC13_OPTION:
    {type: INT16, default: 0, min: 0, max: 400, unit: "", description: "RC channel 13 auxiliary function (ArduPilot's RCn_OPTION numbers; the protocol page's RC input lists those emulated): acted on when its switch moves to low (< 1200), middle or high (> 1800) and stays 200 ms"}
  RC14_OPTION:
    {type: INT16, default: 0, min: 0, max: 400, unit: "", description: "RC channel 14 auxiliary function (ArduPilot's RCn_OPTION numbers; the protocol page's RC input lists those emulated): acted on when its switch moves to low (< 1200), middle or high (> 1800) and stays 200 ms"}
  RC15_OPTION:
    {type: INT16, default: 0, min: 0, max: 400, unit: "", description: "RC channel 15 auxiliary function (ArduPilot's RCn_OPTION numbers; the protocol page's RC input lists those emulated): acted on when its switch moves to low (< 1200), middle or high (> 1800) and stays 200 ms"}
  RC16_OPTION:
    {type: INT16, default: 0, min: 0, max: 400, unit: "", description: "RC channel 16 auxiliary function (ArduPilot's RCn_OPTION numbers; the protocol page's RC input lists those emulated): acted on when its switch moves to low (< 1200), middle or high (> 1800) and stays 200 ms"}
