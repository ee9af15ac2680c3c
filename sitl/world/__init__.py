"""The simulated world: the airframe, the physics (:mod:`sitl.world.dynamics`: the paper's equations), the
vehicle, the weather, the battery and the sensors (IMU, barometer, compass, GPS, RC receiver) -- what
ArduPilot's SITL simulates around its firmware.  It never sees the firmware's internals."""
