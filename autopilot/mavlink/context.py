"""What a handler sees: the vehicle, the GCS and the channel the message came on."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # pragma: no cover
    from autopilot.firmware import Firmware
    from autopilot.mavlink.channel import Channel
    from autopilot.mavlink.gcs import GCS


@dataclass
class Context:
    fw: Firmware
    gcs: GCS
    channel: Channel
