"""MAVLink 2 message signing, as ArduPilot's GCS_Signing does it.

* The key (32 bytes) and a timestamp are kept in the HAL's key store (the simulator: ``signing-N.key`` in
  the work folder, readable by its owner only); SETUP_SIGNING saves a new one and, once it is saved,
  activates it on every link.  A key of all zeros with timestamp 0 turns signing off.  The key is never
  sent, logged or echoed.
* With a key, every message the vehicle sends is signed (link id = the channel's index), and every message
  it receives must carry a valid signature: SHA-256 of key + frame, a timestamp newer than the last one of
  its stream (link id, system, component) -- so a replay is refused -- and, for a stream not seen before,
  at most one minute behind the vehicle's own timestamp.  At most 16 streams are tracked (MAVLink's
  MAVLINK_MAX_SIGNING_STREAMS); a new stream beyond that is refused.  Unsigned or wrongly signed messages
  are dropped, except RADIO_STATUS and RADIO, which ArduPilot accepts unsigned.  ArduPilot also accepts
  anything on its channel 0 (USB, assumed secure); here no link is exempt unless the user names it.
* The timestamp counts 10 us since 2015-01-01 UTC and never goes back: at boot it is the stored one plus a
  minute (ArduPilot's rule) or the real-time clock, whichever is later, and it is saved every 30 s.

pymavlink's own ``check_signature`` is not used for incoming frames: it records a new stream's timestamp
before it checks the signature, so one forged packet with a future timestamp would lock out the real
ground station.
"""

from __future__ import annotations

import hashlib
import hmac
from collections import OrderedDict

from autopilot.mavlink.codec import SIGNATURE_LEN, SIGNED, STX_V2, Message, mavlink
from autopilot.mavlink.context import Context
from autopilot.severity import SEV_WARNING

EPOCH_2015_US = 1_420_070_400 * 1_000_000
ONE_MINUTE = 60 * 100_000                  # in 10 us units
SAVE_INTERVAL_US = 30_000_000
MAX_STREAMS = 16
UNSIGNED_OK = frozenset({mavlink.MAVLINK_MSG_ID_RADIO_STATUS, mavlink.MAVLINK_MSG_ID_RADIO})


def timestamp_of(unix_us: int) -> int:
    """A signing timestamp (10 us since 2015) from Unix microseconds."""
    return max(0, (unix_us - EPOCH_2015_US) // 10)


class Signing:
    def __init__(self, key: bytes | None = None, timestamp: int = 0):
        self.key: bytes | None = None
        self.timestamp = 0
        self.streams: OrderedDict[tuple[int, int, int], int] = OrderedDict()
        self.refused = 0                    # messages dropped for a missing or bad signature
        self._saved_timestamp = 0
        self._next_save_us = SAVE_INTERVAL_US
        if key is not None:
            self.activate(key, timestamp)

    @property
    def active(self) -> bool:
        return self.key is not None

    def activate(self, key: bytes, timestamp: int) -> None:
        """Use ``key`` from now on (all zeros with timestamp 0: signing off)."""
        if len(key) != 32:
            raise ValueError("a signing key has 32 bytes")
        if timestamp == 0 and not any(key):
            self.key = None
        else:
            self.key = bytes(key)
            self.timestamp = max(self.timestamp, timestamp)
        self.streams.clear()

    def advance(self, unix_us: int) -> None:
        """Keep the timestamp at least the real-time clock (called every tick)."""
        ts = timestamp_of(unix_us)
        if ts > self.timestamp:
            self.timestamp = ts

    def accept(self, msg: Message, frame: bytes, exempt: bool) -> bool:
        """True when ``msg`` (received as ``frame``) may be handled."""
        if self.key is None or exempt:
            return True
        if frame[0] == STX_V2 and frame[2] & SIGNED and self._check(frame, msg.get_srcSystem(),
                                                                   msg.get_srcComponent()):
            return True
        if msg.get_msgId() in UNSIGNED_OK:
            return True
        self.refused += 1
        return False

    def _check(self, frame: bytes, sysid: int, compid: int) -> bool:
        sig = frame[-SIGNATURE_LEN:]
        link_id = sig[0]
        ts = int.from_bytes(sig[1:7], "little")
        stream = (link_id, sysid, compid)
        last = self.streams.get(stream)
        if last is not None and ts <= last:
            return False                                  # a replay, or out of order
        if last is None and (ts + ONE_MINUTE < self.timestamp or len(self.streams) >= MAX_STREAMS):
            return False
        assert self.key is not None, "verifying without a key"
        digest = hashlib.sha256(self.key + frame[:-6]).digest()[:6]
        if not hmac.compare_digest(digest, sig[7:]):
            return False
        self.streams[stream] = ts
        if ts > self.timestamp:
            self.timestamp = ts
        return True

    def configure(self, encoder: mavlink.MAVLink, link_id: int) -> None:
        """Sign (or stop signing) what ``encoder`` packs, from the current timestamp on."""
        s = encoder.signing
        if self.key is None:
            s.secret_key, s.sign_outgoing = None, False
            return
        s.secret_key, s.sign_outgoing, s.link_id = self.key, True, link_id & 0xFF
        if s.timestamp < self.timestamp:
            s.timestamp = self.timestamp

    def sign_frames(self, encoder: mavlink.MAVLink, data: bytes, ends: list[int], times: list[int],
                    unix_epoch_us: int) -> bytes:
        """Frames the flight core packed for ``encoder``'s channel -- signed flag set, the 13 bytes of the
        signature left zero (:func:`autopilot.mavlink.wire.pack_frame`) -- signed as pymavlink signs what the
        encoder packs: link id, a timestamp one past the last (and never behind the real-time clock at the
        frame's period, ``times`` [us of simulated time]), SHA-256 of key + frame.  ``ends``: where each
        frame ends in ``data``."""
        s = encoder.signing
        key = s.secret_key
        out = bytearray(data)
        ts = max(s.timestamp, self.timestamp)
        start = 0
        for end, t in zip(ends, times):
            if unix_epoch_us:
                clock = timestamp_of(unix_epoch_us + t)
                if clock > ts:
                    ts = clock
            sig = end - SIGNATURE_LEN
            out[sig] = s.link_id
            out[sig + 1:sig + 7] = ts.to_bytes(6, "little")
            out[sig + 7:end] = hashlib.sha256(key + out[start:sig + 7]).digest()[:6]
            ts += 1
            start = end
        s.timestamp = ts              # (the encoder's, as pymavlink's own signing leaves it: note_sent takes it up)
        return bytes(out)

    @property
    def next_save_us(self) -> int:
        """When :meth:`save_due` is next asked to save [us of simulated time]."""
        return self._next_save_us

    def note_sent(self, encoder: mavlink.MAVLink) -> None:
        """What an encoder used is never used again (each packet it signs takes one timestamp)."""
        if encoder.signing.timestamp > self.timestamp:
            self.timestamp = encoder.signing.timestamp

    def save_due(self, now_us: int) -> bool:
        """True every 30 s of simulated time when the timestamp has moved on (ArduPilot saves it as often)."""
        if self.key is None or now_us < self._next_save_us:
            return False
        self._next_save_us = now_us + SAVE_INTERVAL_US
        if self.timestamp == self._saved_timestamp:
            return False
        self._saved_timestamp = self.timestamp
        return True


MAX_TIMESTAMP = (1 << 48) - 1              # the signature block carries 48 bits


def handle_SETUP_SIGNING(ctx: Context, msg: Message) -> list[Message]:
    """Save the key, then use it (ArduPilot answers nothing; a key that cannot be saved is not used)."""
    key = bytes(msg.secret_key)
    if len(key) != 32 or not 0 <= msg.initial_timestamp <= MAX_TIMESTAMP:
        ctx.fw.statustext(SEV_WARNING, "Signing: SETUP_SIGNING refused (key or timestamp out of range)")
        return []
    ctx.fw.setup_signing(key, msg.initial_timestamp)
    return []


HANDLERS = {"SETUP_SIGNING": handle_SETUP_SIGNING}
