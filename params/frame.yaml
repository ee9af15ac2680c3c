group: FRAME
description: >
  What the firmware believes about the vehicle it flies: frame layout and the
  model used to turn thrust and moment demands into rotor speeds (the paper's
  equations (25)-(29)).  The defaults are Table 1 of the paper; the harness
  sets them from the airframe file it flies, and they may deliberately
  differ from the simulated vehicle (robustness tests do exactly that).
params:
  FRAME_CLASS:
    {type: INT8, default: 1, min: 1, max: 1, unit: "",
     description: "frame class, 1 = quad (the only class simulated)"}
  FRAME_CLASS:
    {type: INT8, default: 1, min: 1, max: 1, unit: "",
     description: "airframe class as ArduCopter numbers it (ground stations read it): 1 = quad, the only one simulated"}
  FRAME_TYPE:
    {type: INT8, default: 1, min: 0, max: 1, unit: "",
     description: "motor layout, 0 = plus (paper equations (10)-(13)), 1 = X (ArduCopter quad-X order)"}
  MDL_MASS:
    {type: REAL32, default: 0.62, min: 0.05, max: 50.0, unit: kg,
     description: "vehicle mass, for hover-thrust feed-forward"}
  MDL_IXX:
    {type: REAL32, default: 0.01, min: 1.0e-5, max: 10.0, unit: kg m^2,
     description: "moment of inertia about body x, to turn roll acceleration into moment"}
  MDL_IYY:
    {type: REAL32, default: 0.01, min: 1.0e-5, max: 10.0, unit: kg m^2,
     description: "moment of inertia about body y"}
  MDL_IZZ:
    {type: REAL32, default: 0.01, min: 1.0e-5, max: 10.0, unit: kg m^2,
     description: "moment of inertia about body z"}
  MDL_ARM_LEN:
    {type: REAL32, default: 0.187, min: 0.02, max: 5.0, unit: m,
     description: "distance from the centre of gravity to each rotor"}
  MDL_KF:
    {type: REAL32, default: 3.13e-5, min: 1.0e-8, max: 1.0e-2, unit: N s^2,
     description: "rotor thrust coefficient k_f (F = k_f * Omega^2)"}
  MDL_KM:
    {type: REAL32, default: 7.5e-7, min: 1.0e-10, max: 1.0e-3, unit: N m s^2,
     description: "rotor drag-moment coefficient k_M (M = k_M * Omega^2)"}
  MOT_OMEGA_MIN:
    {type: REAL32, default: 40.0, min: 0.0, max: 5000.0, unit: rad/s,
     description: "lowest rotor speed commanded while armed (idle)"}
  MOT_OMEGA_MAX:
    {type: REAL32, default: 312.0, min: 1.0, max: 5000.0, unit: rad/s,
     description: "highest rotor speed commanded"}
