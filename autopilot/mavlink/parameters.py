"""Parameter microservice: PARAM_REQUEST_LIST, PARAM_REQUEST_READ, PARAM_SET.

Values travel as ArduPilot sends them (C-cast): an integer parameter is the
float of its value.  A PARAM_SET is stored as GCS_Param and AP_Param::set_float
store it (:meth:`autopilot.params.ParamSpec.coerce`): a float as sent, an integer
truncated and clamped to its type, whatever the documented range; a NaN or an
infinity, or an unknown name, is ignored without a reply (as is a
PARAM_REQUEST_READ of an unknown name).  An accepted value is applied at once (a
read that follows sees it, as in ArduPilot) and echoed on every channel (with
exactly the float32 stored) once it is saved; a value that cannot be saved goes
back to the disk's, and the echo of that value with a STATUSTEXT says so.  Setting
a value it already has is echoed at once.
Lists are paced (see ``GCS.PARAMS_PER_TICK`` and the link's bulk budget).
"""

from __future__ import annotations

from autopilot.interfaces import Vehicle
from autopilot.mavlink.channel import Channel
from autopilot.mavlink.codec import Message, decode_text, encode_text, mavlink
from autopilot.mavlink.context import Context
from autopilot.params import NonFiniteValueError, UnknownParameterError
from autopilot.severity import SEV_WARNING

ECHO_INDEX = 65535           # ArduPilot echoes sets and reads by name with index 65535


def param_value_msg(fw: Vehicle, name: str, index: int) -> Message:
    spec = fw.params.spec(name)
    return mavlink.MAVLink_param_value_message(encode_text(name, 16), float(fw.params[name]), spec.mav_type,
                                               len(fw.params), index)


def send_queued(fw: Vehicle, ch: Channel, limit: int) -> None:
    room = ch.link.bulk_room()
    n = limit if room is None else min(limit, room)
    names = fw.params
    for _ in range(n):
        if not ch.param_queue:
            break
        index = ch.param_queue.popleft()
        ch.send(param_value_msg(fw, names.name_at(index), index))
        ch.link.take_bulk()


def handle_PARAM_REQUEST_LIST(ctx: Context, msg: Message) -> list[Message]:
    ch = ctx.channel
    ch.param_queue.clear()
    ch.param_queue.extend(range(len(ctx.fw.params)))
    return []


def handle_PARAM_REQUEST_READ(ctx: Context, msg: Message) -> list[Message]:
    params = ctx.fw.params
    try:
        if msg.param_index >= 0:
            name = params.name_at(msg.param_index)
        else:
            name = decode_text(msg.param_id)
            params.spec(name)
    except UnknownParameterError:
        return []                              # as GCS_Param's param_io_timer: no such parameter, no reply
    # as GCS_Param.cpp: the reply carries the index asked for (-1, sent as 65535, for a read by name)
    return [param_value_msg(ctx.fw, name, msg.param_index if msg.param_index >= 0 else ECHO_INDEX)]


def handle_PARAM_SET(ctx: Context, msg: Message) -> list[Message]:
    fw = ctx.fw
    name = decode_text(msg.param_id)
    try:
        stored = fw.params.spec(name).coerce(msg.param_value)
    except (UnknownParameterError, NonFiniteValueError):
        return []                              # GCS_MAVLINK::handle_param_set: ignored, no reply
    if stored == fw.params[name] and not fw.param_pending(name):
        return [param_value_msg(fw, name, ECHO_INDEX)]        # unchanged: nothing to save, echoed at once
    channel = ctx.channel

    def saved(error: str | None) -> None:
        if error is None:
            ctx.gcs.broadcast(param_value_msg(fw, name, ECHO_INDEX))
        else:                                  # not durable: back to the disk's value, the echo says so
            fw.statustext(SEV_WARNING, f"Param {name}: not saved ({error})")
            channel.send(param_value_msg(fw, name, ECHO_INDEX))

    fw.set_param_durably(name, stored, saved)
    return []


HANDLERS = {
    "PARAM_REQUEST_LIST": handle_PARAM_REQUEST_LIST,
    "PARAM_REQUEST_READ": handle_PARAM_REQUEST_READ,
    "PARAM_SET": handle_PARAM_SET,
}
