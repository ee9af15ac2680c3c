"""What a handler sees: the vehicle, the link layer's shared services and the channel the message came on.

Typed against protocols (:mod:`autopilot.interfaces` for the vehicle, :class:`LinkServices` for the GCS),
so a handler knows from its types what it may touch, and nothing here imports the firmware, the GCS or a
service module: each microservice's state is a class of its own module (``missions.Uploads``,
``ftp.FtpServer``, ...), which ``ctx.gcs.service(Uploads)`` gives its handlers.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, TypeVar

from autopilot.interfaces import Vehicle
from autopilot.mavlink.channel import Channel
from autopilot.mavlink.codec import Message

S = TypeVar("S")


class LinkServices(Protocol):
    """The link layer (the GCS) as the handlers use it."""

    def service(self, kind: type[S]) -> S: ...          # a microservice's state, kept for all channels
    def broadcast(self, msg: Message) -> None: ...
    def mission_current_now(self) -> None: ...


@dataclass
class Context:
    fw: Vehicle
    gcs: LinkServices
    channel: Channel
