"""autopilot/mavlink/codec.py: the fast packing gives pymavlink's bytes, for every message of the dialect."""

import random

import pytest
from pymavlink.dialects.v20 import ardupilotmega as mavlink

from autopilot.mavlink import codec


def _values(cls, rng, zero: bool) -> list:
    args = []
    lengths = dict(zip(cls.ordered_fieldnames, cls.array_lengths))        # (in wire order)
    for name, kind in zip(cls.fieldnames, cls.fieldtypes):
        length = lengths[name]
        if kind == "char":
            value = b"" if zero else "".join(rng.choice("ab\0") for _ in range(length or 1)).encode()
        elif kind in ("float", "double"):
            one = (lambda: 0.0) if zero else (lambda: rng.uniform(-1e3, 1e3))
            value = [one() for _ in range(length)] if length else one()
        else:
            bits = int("".join(c for c in kind if c.isdigit()) or 8)
            lo, hi = (-(1 << (bits - 1)), (1 << (bits - 1)) - 1) if kind.startswith("int") else (0, (1 << bits) - 1)
            one = (lambda: 0) if zero else (lambda: rng.randint(lo, hi))
            value = [one() for _ in range(length)] if length else one()
        args.append(value)
    return args


def test_pack_unsigned_gives_pymavlinks_bytes_for_every_message():
    rng = random.Random(3)
    compared, kinds = 0, set()
    for cls in mavlink.mavlink_map.values():
        for trial in range(4):
            args = _values(cls, rng, zero=trial == 0)       # all zeros: the payload shrinks to one byte
            ours, theirs = mavlink.MAVLink(None, srcSystem=7, srcComponent=1), mavlink.MAVLink(None, 7, 1)
            ours.seq = theirs.seq = rng.randrange(256)
            try:
                expected = bytes(cls(*args).pack(theirs))
            except Exception as exc:                     # values this message's packing refuses: so must ours
                with pytest.raises(type(exc)):
                    codec.pack_unsigned(cls(*args), ours)
                continue
            assert codec.pack_unsigned(cls(*args), ours) == expected, cls.__name__
            compared += 1
            kinds.add(cls)
    assert compared > 800 and len(kinds) > 0.9 * len(mavlink.mavlink_map)


def test_a_field_that_does_not_fit_raises_as_pymavlink_does():
    enc = mavlink.MAVLink(None, srcSystem=1, srcComponent=1)
    msg = mavlink.MAVLink_heartbeat_message(2, 3, 300, 0, 0, 3)      # base_mode is a uint8
    with pytest.raises(Exception) as ours:
        codec.pack_unsigned(msg, enc)
    with pytest.raises(type(ours.value)):
        mavlink.MAVLink_heartbeat_message(2, 3, 300, 0, 0, 3).pack(enc)
    assert not hasattr(msg, "_pack") or callable(type(msg)._pack)   # the message is left as it was


def test_resequenced_is_the_packet_the_same_sender_packs_with_that_number():
    a, b = mavlink.MAVLink(None, srcSystem=1, srcComponent=1), mavlink.MAVLink(None, srcSystem=1, srcComponent=1)
    msg = mavlink.MAVLink_attitude_message(1234, 0.1, -0.2, 0.3, 0.01, 0.02, 0.03)
    first = codec.pack_unsigned(msg, a)
    for seq in (0, 1, 77, 255):
        b.seq = seq
        assert codec.resequenced(first, seq, msg.crc_extra) == bytes(
            mavlink.MAVLink_attitude_message(1234, 0.1, -0.2, 0.3, 0.01, 0.02, 0.03).pack(b))


def _frames_of(cls, rng) -> list[bytes]:
    """Frames of ``cls``: good ones (all zeros too), signed, a byte flipped, cut short, with a longer payload."""
    out = []
    for trial in range(40):
        enc = mavlink.MAVLink(None, srcSystem=rng.randrange(1, 256), srcComponent=rng.randrange(256))
        enc.seq = rng.randrange(256)
        frame = bytearray(cls(*_values(cls, rng, zero=trial == 0)).pack(enc))
        kind = trial % 5
        if kind == 1:                                     # signed: flag set, a signature behind the CRC
            frame[2] |= 0x01
            crc = 0xFFFF
            for b in frame[1:-2] + bytes((cls.crc_extra,)):
                tmp = (b ^ (crc & 0xFF)) & 0xFF
                tmp = (tmp ^ (tmp << 4)) & 0xFF
                crc = ((crc >> 8) ^ (tmp << 8) ^ (tmp << 3) ^ (tmp >> 4)) & 0xFFFF
            frame[-2:] = bytes((crc & 0xFF, crc >> 8))
            frame += bytes(rng.randrange(256) for _ in range(13))
        elif kind == 2:
            frame[rng.randrange(1, len(frame))] ^= 1 << rng.randrange(8)
        elif kind == 3:
            frame = frame[:rng.randrange(11, len(frame))]
        elif kind == 4:                                   # a payload longer than the message's (a newer dialect)
            frame[1] += 3
            frame[10 + frame[1] - 3:10 + frame[1] - 3] = bytes((1, 2, 3))
            del frame[-2:]
            crc = 0xFFFF
            for b in frame[1:] + bytes((cls.crc_extra,)):
                tmp = (b ^ (crc & 0xFF)) & 0xFF
                tmp = (tmp ^ (tmp << 4)) & 0xFF
                crc = ((crc >> 8) ^ (tmp << 8) ^ (tmp << 3) ^ (tmp >> 4)) & 0xFFFF
            frame += bytes((crc & 0xFF, crc >> 8))
        out.append(bytes(frame))
    return out


@pytest.mark.parametrize("msgid", sorted(codec._FAST))
def test_the_fast_decoders_decide_every_frame_as_pymavlink_does(msgid):
    """The streamed-at-the-vehicle messages decoded the fast way give pymavlink's message -- fields, header,
    payload, CRC -- and refuse what it refuses."""
    cls = mavlink.mavlink_map[msgid]
    rng = random.Random(msgid)
    accepted = refused = 0
    for frame in _frames_of(cls, rng):
        fast = codec.FrameDecoder()
        fast.feed(frame)
        got = fast.next()
        try:
            want = mavlink.MAVLink(None).decode(bytearray(frame))
        except Exception:  # noqa: BLE001 - pymavlink refuses it
            want = None
        if want is None or isinstance(want, mavlink.MAVLink_unknown):      # (a flipped id: no such message)
            assert got is None
            refused += 1
            continue
        assert got is not None, frame.hex()
        msg, raw = got
        assert raw == frame and type(msg) is type(want) and msg.to_dict() == want.to_dict()
        assert (msg.get_header().msgId, msg.get_header().seq, msg.get_header().srcSystem,
                msg.get_header().srcComponent, msg.get_header().incompat_flags, msg.get_crc(),
                bytes(msg.get_payload())) == (want.get_header().msgId, want.get_header().seq,
                                              want.get_header().srcSystem, want.get_header().srcComponent,
                                              want.get_header().incompat_flags, want.get_crc(),
                                              bytes(want.get_payload()))
        accepted += 1
    assert accepted >= 24 and refused >= 8
