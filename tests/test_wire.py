"""autopilot/mavlink/wire.py: the frames the flight core packs are byte for byte pymavlink's, plain and compiled."""

import random

import numpy as np
import pytest

from autopilot import fields
from autopilot.mavlink import streamed, wire
from autopilot.mavlink.codec import mavlink
from sitl.core import flightcore, jit

#: each type code's range of values
_RANGES = {fields.T_U8: (0, 255), fields.T_I8: (-128, 127), fields.T_U16: (0, 65535), fields.T_I16: (-32768, 32767),
           fields.T_U32: (0, 2**32 - 1), fields.T_I32: (-2**31, 2**31 - 1), fields.T_U64: (0, 2**53),
           fields.T_I64: (-2**53, 2**53)}


def _values(m: int, rng: random.Random, zeros: bool) -> tuple[list[float], list]:
    """Random values for message ``m`` of the streamed tables (as the flat float list pack_frame takes and
    as pymavlink's constructor arguments); with ``zeros`` most of them 0 (the trailing-zero cut)."""
    flat: list[float] = []
    args: list = []
    first = int(streamed.MESSAGES[m, wire.M_FIELD0])
    for i in range(int(streamed.MESSAGES[m, wire.M_FIELDS])):
        code, count = int(streamed.FIELDS[first + i, fields.FD_TYPE]), int(streamed.FIELDS[first + i, fields.FD_COUNT])
        items = []
        for _ in range(count):
            if zeros and rng.random() < 0.8:
                x: float = 0
            elif code in (fields.T_F32, fields.T_F64):
                x = float(np.float32(rng.uniform(-1e4, 1e4))) if code == fields.T_F32 else rng.uniform(-1e9, 1e9)
            else:
                x = rng.randint(*_RANGES[code])
            items.append(x)
            flat.append(float(x))
        args.append(items if count > 1 else items[0])
    return flat, args


def _pymavlink_frame(name: str, args: list, seq: int, sysid: int, compid: int) -> bytes:
    enc = mavlink.MAVLink(None, srcSystem=sysid, srcComponent=compid)
    enc.seq = seq
    return bytes(wire.message_class(name)(*args).pack(enc))


@pytest.mark.parametrize("compiled", [False, True])
def test_every_streamed_message_packs_as_pymavlink_packs_it(compiled):
    pack = wire.pack_frame
    if compiled:
        jit.start_compiling(wait=True)
        pack = flightcore.compiled.get("pack_frame")
        if pack is None:
            pytest.fail("numba is a dependency: the compiled pack_frame must be there")
    rng = random.Random(7)
    scratch = fields.Scratch()
    out = np.zeros(2 * wire.MAX_FRAME, dtype=np.uint8)
    checked = 0
    for m, name in enumerate(streamed.NAMES):
        for trial in range(12):
            flat, args = _values(m, rng, zeros=trial % 3 == 2)
            seq, sysid, compid = rng.randint(0, 255), rng.randint(1, 255), rng.randint(0, 255)
            values = np.array(flat)
            end = pack(out, 3, streamed.MESSAGES, streamed.FIELDS, m, values, seq, sysid, compid, False,
                       scratch.f32, scratch.b32, scratch.f64, scratch.b64)
            assert bytes(out[3:end]) == _pymavlink_frame(name, args, seq, sysid, compid), name
            checked += 1
    assert checked == 12 * streamed.N_STREAMED


def test_a_signed_frame_leaves_room_for_its_signature_over_the_same_bytes():
    """Signed: the incompat flag set, the checksum over that header, 13 bytes left for the link layer."""
    rng = random.Random(3)
    scratch = fields.Scratch()
    out = np.zeros(wire.MAX_FRAME, dtype=np.uint8)
    m = streamed.ATTITUDE
    flat, args = _values(m, rng, zeros=False)
    end = wire.pack_frame(out, 0, streamed.MESSAGES, streamed.FIELDS, m, np.array(flat), 9, 1, 1, True,
                          scratch.f32, scratch.b32, scratch.f64, scratch.b64)
    plain = _pymavlink_frame("ATTITUDE", args, 9, 1, 1)
    frame = bytes(out[:end])
    assert len(frame) == len(plain) + wire.SIGNATURE_LEN and frame[2] == wire.SIGNED
    assert frame[-wire.SIGNATURE_LEN:] == bytes(wire.SIGNATURE_LEN)
    crc = 0xFFFF
    for b in frame[1:len(plain) - 2]:
        crc = wire.crc_accumulate(b, crc)
    crc = wire.crc_accumulate(int(streamed.MESSAGES[m, wire.M_CRC_EXTRA]), crc)
    assert frame[len(plain) - 2:len(plain)] == bytes((crc & 0xFF, crc >> 8))


def test_the_tables_are_read_from_pymavlink_and_refuse_what_they_cannot_pack():
    messages, _ = wire.message_table(("HEARTBEAT",))
    assert messages[0, wire.M_ID] == mavlink.MAVLINK_MSG_ID_HEARTBEAT and messages[0, wire.M_PAYLOAD] == 9
    with pytest.raises(ValueError, match="character fields"):
        wire.message_table(("STATUSTEXT",))
