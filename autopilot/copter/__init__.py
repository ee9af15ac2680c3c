"""ArduCopter's vehicle code, split as ArduCopter splits it (the Copter class's files): each module here is the
part of the firmware one of those files holds, as an object with its own state that the firmware
(:class:`autopilot.firmware.Firmware`, Copter.cpp: the task table, the main loop, the mode changes, the
command facade) owns and calls from its tasks.

=====================  ==============================================================
``arming``             AP_Arming_Copter / motors.cpp: the pre-arm checks, arm, disarm, auto-disarm
``switches``           RC_Channel_Copter: the flight-mode switch
``events``             events.cpp: the radio and battery failsafes
``ekf_check``          ekf_check.cpp: the EKF's variances, its failsafe, its messages
``crash_check``        crash_check.cpp
``land_detector``      land_detector.cpp
``fence``              fence.cpp: the fence's zones from the FENCE plan, its breaches acted on
``parameters``         Parameters.cpp / AP_Param's saving: parameters, plans and the signing key kept durably
``wake``               (xquad-sitl's own) the wake table: when the firmware's Python is next needed, and what
                       the flight core does until then
=====================  ==============================================================
"""
