"""What a handler sees: the vehicle, the link layer's shared services and the channel the message came on.

Typed against protocols (:mod:`autopilot.interfaces` for the vehicle, :class:`LinkServices` for the GCS),
so a handler knows from its types what it may touch, and nothing here imports the firmware or the GCS.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

from autopilot.interfaces import Vehicle
from autopilot.mavlink.channel import Channel
from autopilot.mavlink.ftp import FtpServer
from autopilot.mavlink.log_transfer import LogTransfer
from autopilot.mavlink.missions import Uploads
from autopilot.ratelimit import ReasonLimiter


class LinkServices(Protocol):
    """The state the link layer keeps for all its channels (the GCS), as the handlers use it."""

    @property
    def mission_uploads(self) -> Uploads: ...          # the mission microservice's uploads under way
    @property
    def ftp(self) -> FtpServer: ...                     # MAVLink FTP's sessions
    @property
    def log_transfer(self) -> LogTransfer: ...          # the log download under way
    @property
    def setpoint_texts(self) -> ReasonLimiter: ...      # the setpoint refusals said lately
    @property
    def executed_commands(self) -> dict: ...            # (sender, command) -> (time_us, result), for retries

    def broadcast(self, msg) -> None: ...
    def mission_current_now(self) -> None: ...


@dataclass
class Context:
    fw: Vehicle
    gcs: LinkServices
    channel: Channel
