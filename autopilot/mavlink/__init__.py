"""The firmware's MAVLink ground-station interface, one module per microservice.

Each handler is named after the packet it handles (``handle_PARAM_SET``), takes
a :class:`~autopilot.mavlink.context.Context` and the decoded message, and
returns the messages to send back on the same channel, so every microservice
is testable without sockets.  pymavlink's generated ``ardupilotmega`` dialect
is the codec.
"""
