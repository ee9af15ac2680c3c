"""Mission microservice: upload, download, clear and current item, for missions, fences and rally points.

Upload: MISSION_COUNT -> (MISSION_REQUEST -> MISSION_ITEM_INT or MISSION_ITEM) *
count -> MISSION_ACK.  The requests are the legacy MISSION_REQUEST, as ArduPilot's
MissionItemProtocol::queued_request_send sends them (clients answer either form).  Each item is checked as it arrives; the first one that cannot
be flown ends the upload with its MAV_MISSION_RESULT and the stored plan is
left whole (uploads are atomic).  A request not answered within
REQUEST_TIMEOUT_US (1 s, as ArduPilot) is sent again, and an upload that makes no
progress for UPLOAD_TIMEOUT_US is abandoned (MAV_MISSION_OPERATION_CANCELLED).
Download: MISSION_REQUEST_LIST -> MISSION_COUNT, then each MISSION_REQUEST_INT
(or MISSION_REQUEST) is answered with MISSION_ITEM_INT (or MISSION_ITEM).
MISSION_ITEM with current = 2 is a guided "go to" (DroneKit's simple_goto).
MISSION_WRITE_PARTIAL_LIST replaces a range of the stored items the same way.

As ArduPilot's MissionItemProtocol, an upload belongs to the system and component that sent its
MISSION_COUNT (one upload per mission type, whatever the link): a MISSION_COUNT from anyone else is
DENIED while it lasts, and so is an item of the requested sequence number from anyone else; downloads
of that type are DENIED until it ends, and clearing it fails with MAV_MISSION_ERROR.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

from autopilot.fence import FenceError, zones_from_items
from autopilot.interfaces import Vehicle
from autopilot.mavlink import points
from autopilot.mavlink.channel import Channel
from autopilot.mavlink.codec import Message, Sender, mavlink
from autopilot.mavlink.command_args import Command, location_ned
from autopilot.mavlink.context import Context
from autopilot.mavlink.parameters import ECHO_INDEX, param_value_msg
from autopilot.mavlink.telemetry import msg_MISSION_CURRENT
from autopilot.mission import (
    FENCE,
    MAX_ITEMS,
    MISSION,
    MISSION_TYPES,
    RALLY,
    MissionItem,
    from_float_item,
    from_int_item,
    int_frame,
    plan_not_saved,
    validate,
)
from autopilot.severity import SEV_INFO, SEV_WARNING

REQUEST_TIMEOUT_US = 1_000_000
UPLOAD_TIMEOUT_US = 30_000_000


@dataclass
class Upload:
    mission_type: int
    count: int
    partner: tuple[int, int]
    channel: Channel                      # the Channel it came on: requests and the final ACK go there
    items: list[MissionItem] = field(default_factory=list)
    tail: list[MissionItem] = field(default_factory=list)     # MISSION_WRITE_PARTIAL_LIST: the stored items after the part
    last_request_us: int = 0
    last_progress_us: int = 0
    retries: int = 0

    @property
    def next_seq(self) -> int:
        return len(self.items)


def _ack(partner: Sender, mission_type: int, result: int) -> Message:
    return mavlink.MAVLink_mission_ack_message(partner[0], partner[1], result, mission_type)


def _request(up: Upload) -> Message:
    return mavlink.MAVLink_mission_request_message(up.partner[0], up.partner[1], up.next_seq, up.mission_type)


def _sender(msg: Message) -> tuple[int, int]:
    return msg.get_srcSystem(), msg.get_srcComponent()


class Uploads(dict[int, Upload]):
    """mission type -> the :class:`Upload` under way (the GCS keeps one of these for all its links)."""


def _uploads(ctx: Context) -> Uploads:
    return ctx.gcs.service(Uploads)


def _busy(ctx: Context, mtype: int, partner: Sender) -> bool:
    """True when someone other than ``partner`` is uploading ``mtype``."""
    up = _uploads(ctx).get(mtype)
    return up is not None and up.partner != partner


def _upload_refused(ctx: Context, mtype: int, partner: Sender) -> list[Message] | None:
    """The MISSION_ACK refusing an upload of ``mtype`` from ``partner`` (unknown type, someone else's upload
    under way), or None; the same sender starting again drops its own upload."""
    if mtype not in MISSION_TYPES:
        return [_ack(partner, mtype, mavlink.MAV_MISSION_UNSUPPORTED)]
    if _busy(ctx, mtype, partner):
        return [_ack(partner, mtype, mavlink.MAV_MISSION_DENIED)]
    _uploads(ctx).pop(mtype, None)
    return None


def handle_MISSION_COUNT(ctx: Context, msg: Message) -> list[Message]:
    mtype = getattr(msg, "mission_type", MISSION)
    partner = _sender(msg)
    refused = _upload_refused(ctx, mtype, partner)
    if refused:
        return refused
    uploads = _uploads(ctx)
    if msg.count > MAX_ITEMS:
        return [_ack(partner, mtype, mavlink.MAV_MISSION_NO_SPACE)]
    if msg.count == 0:
        return _store(ctx, {mtype: []}, partner, mtype, "")
    now = ctx.fw.time_us
    up = Upload(mtype, msg.count, partner, ctx.channel, last_request_us=now, last_progress_us=now)
    uploads[mtype] = up
    return [_request(up)]


def handle_MISSION_WRITE_PARTIAL_LIST(ctx: Context, msg: Message) -> list[Message]:
    """Replace items start_index..end_index of the stored plan (end_index may be one past its end: append),
    as MissionItemProtocol::handle_mission_write_partial_list; the plan is stored whole when the part is in."""
    mtype = getattr(msg, "mission_type", MISSION)
    partner = _sender(msg)
    refused = _upload_refused(ctx, mtype, partner)
    if refused:
        return refused
    stored = list(ctx.fw.missions.items[mtype])
    start, end = msg.start_index, msg.end_index
    if not (0 <= start <= end <= len(stored)) or end + 1 > MAX_ITEMS:
        ctx.fw.statustext(SEV_WARNING, "Flight plan update rejected")
        return [_ack(partner, mtype, mavlink.MAV_MISSION_ERROR)]
    uploads = _uploads(ctx)
    now = ctx.fw.time_us
    up = Upload(mtype, end + 1, partner, ctx.channel, items=stored[:start], tail=stored[end + 1:],
                last_request_us=now, last_progress_us=now)
    uploads[mtype] = up
    return [_request(up)]


def _receive_item(ctx: Context, item: MissionItem, sender: Sender) -> list[Message]:
    uploads = _uploads(ctx)
    up = uploads.get(item.mission_type)
    if up is None:
        return []                                      # not uploading: a stray or repeated item
    now = ctx.fw.time_us
    if item.seq != up.next_seq:                        # as MissionItemProtocol: refused, the request repeats
        return [_ack(sender, up.mission_type, mavlink.MAV_MISSION_INVALID_SEQUENCE)]
    if sender != up.partner:
        return [_ack(sender, up.mission_type, mavlink.MAV_MISSION_DENIED)]
    result = validate(item, up.count)
    if result != mavlink.MAV_MISSION_ACCEPTED:
        del uploads[item.mission_type]
        ctx.fw.statustext(SEV_WARNING, f"Mission upload: item {item.seq} refused ({_result_name(result)})")
        return [_ack(up.partner, up.mission_type, result)]
    up.items.append(item)
    up.last_request_us = up.last_progress_us = now
    up.retries = 0
    if up.next_seq < up.count:
        return [_request(up)]
    del uploads[item.mission_type]
    up.items.extend(up.tail)
    if up.mission_type == FENCE:
        try:
            zones_from_items(up.items, ctx.fw.origin)       # polygons whole, circles with a radius
        except FenceError as exc:
            ctx.fw.statustext(SEV_WARNING, f"Fence upload refused: {exc}")
            return [_ack(up.partner, up.mission_type, mavlink.MAV_MISSION_INVALID)]
    # ArduCopter SITL's texts (asked 2026-12-24): a mission "Flight plan received" (MissionItemProtocol_Waypoints),
    # a fence "Fence Indexed OK" (AC_PolyFence_loader indexing it), a rally plan none
    text = {MISSION: "Flight plan received", FENCE: "Fence Indexed OK", RALLY: ""}[up.mission_type]
    return _store(ctx, {up.mission_type: up.items}, up.partner, up.mission_type, text)


def _store(ctx: Context, plans: dict[int, list[MissionItem]], partner: Sender, mtype: int, text: str) -> list[Message]:
    """Save ``plans`` and only then make them current and ACCEPT; a plan that cannot be saved is not
    taken (MAV_MISSION_ERROR, and the stored plan stays as it was)."""
    fw, channel = ctx.fw, ctx.channel

    def saved(error: str | None) -> None:
        if error is None:
            if text:
                fw.statustext(SEV_INFO, text)
            channel.send(_ack(partner, mtype, mavlink.MAV_MISSION_ACCEPTED))
        else:
            fw.statustext(SEV_WARNING, plan_not_saved(error))
            channel.send(_ack(partner, mtype, mavlink.MAV_MISSION_ERROR))

    fw.store_plans(plans, saved)
    # RALLY_TOTAL and FENCE_TOTAL follow (AP_Rally, AC_PolyFence_loader: set_and_save, echoed to every GCS)
    totals = {name: v for name, v in points.totals_of(plans).items() if fw.params[name] != v}
    if totals:
        def echoed(error: str | None) -> None:
            if error is None:
                for name in totals:
                    ctx.gcs.broadcast(param_value_msg(fw, name, ECHO_INDEX))

        fw.set_params_durably(totals, echoed)
    return []


def _result_name(result: int) -> str:
    entry = mavlink.enums["MAV_MISSION_RESULT"].get(result)
    return entry.name.replace("MAV_MISSION_", "") if entry else str(result)


def handle_MISSION_ITEM_INT(ctx: Context, msg: Message) -> list[Message]:
    if msg.current == 2:                               # ArduPilot takes the guided go-to in both forms
        return _guided_goto(ctx, msg, int_form=True)
    return _receive_item(ctx, from_int_item(msg), _sender(msg))


def handle_MISSION_ITEM(ctx: Context, msg: Message) -> list[Message]:
    if msg.current == 2:
        return _guided_goto(ctx, msg)
    return _receive_item(ctx, from_float_item(msg), _sender(msg))


def _guided_goto(ctx: Context, msg: Message, int_form: bool = False) -> list[Message]:
    """MISSION_ITEM(_INT) with current = 2: fly there in GUIDED (DroneKit's simple_goto, ArduPilot's
    'guided WP')."""
    fw = ctx.fw
    partner = _sender(msg)
    if fw.mode is not fw.guided:
        fw.statustext(SEV_WARNING, "Guided go-to refused: not in GUIDED")
        return [_ack(partner, MISSION, mavlink.MAV_MISSION_ERROR)]
    cmd = Command(msg.command, msg.param1, msg.param2, msg.param3, msg.param4, msg.x, msg.y, msg.z,
                  None, 0, partner)
    if int_form:                                       # x, y: degrees * 1e7 in the item's own frame
        cmd = Command(msg.command, 0, 0, 0, 0, msg.x, msg.y, msg.z, int_frame(msg.frame), 0, partner)
    elif msg.frame in (mavlink.MAV_FRAME_GLOBAL, mavlink.MAV_FRAME_GLOBAL_INT):
        cmd = Command(msg.command, 0, 0, 0, 0, int(msg.x * 1e7), int(msg.y * 1e7), msg.z,
                      mavlink.MAV_FRAME_GLOBAL_INT, 0, partner)
    target = location_ned(ctx, cmd)
    if isinstance(target, str) or target[2] > 0.0:
        fw.statustext(SEV_WARNING, f"Guided go-to refused: {target if isinstance(target, str) else 'below home'}")
        return [_ack(partner, MISSION, mavlink.MAV_MISSION_INVALID)]
    why = fw.guided_position(target)
    if why:
        fw.statustext(SEV_WARNING, f"Guided go-to refused: {why}")
        return [_ack(partner, MISSION, mavlink.MAV_MISSION_DENIED)]
    return [_ack(partner, MISSION, mavlink.MAV_MISSION_ACCEPTED)]


def handle_MISSION_REQUEST_LIST(ctx: Context, msg: Message) -> list[Message]:
    mtype = getattr(msg, "mission_type", MISSION)
    partner = _sender(msg)
    if mtype not in MISSION_TYPES:
        return [_ack(partner, mtype, mavlink.MAV_MISSION_UNSUPPORTED)]
    if mtype in _uploads(ctx):
        return [_ack(partner, mtype, mavlink.MAV_MISSION_DENIED)]     # downloads wait for the upload
    return [mavlink.MAVLink_mission_count_message(partner[0], partner[1], download_count(ctx.fw, mtype), mtype)]


def download_count(fw: Vehicle, mtype: int) -> int:
    """Items a download of plan ``mtype`` holds: the mission's item 0, home, is there once home was written
    (:attr:`autopilot.mission.MissionStore.home_written`)."""
    count = fw.missions.count(mtype)
    return max(1, count) if mtype == MISSION and fw.missions.home_written else count


def item_at(fw: Vehicle, mtype: int, seq: int) -> MissionItem | None:
    items = fw.missions.items[mtype]
    if mtype == MISSION and seq == 0 and ((not items and fw.missions.home_written) or fw.missions.first_seq() == 1):
        h = fw.home
        return MissionItem(0, mavlink.MAV_FRAME_GLOBAL_INT, mavlink.MAV_CMD_NAV_WAYPOINT, 0, 1, 0, 0, 0, 0,
                           int(round(h.lat_deg * 1e7)), int(round(h.lon_deg * 1e7)), h.alt_amsl, MISSION)
    if 0 <= seq < len(items):
        if mtype == RALLY:             # MissionItemProtocol_Rally::get_item: the location only
            return replace(items[seq], param1=0.0, param2=0.0, param3=0.0, param4=0.0)
        return items[seq]
    return None


def _send_item(ctx: Context, msg: Message, legacy: bool) -> list[Message]:
    mtype = getattr(msg, "mission_type", MISSION)
    partner = _sender(msg)
    if mtype in _uploads(ctx):
        return [_ack(partner, mtype, mavlink.MAV_MISSION_DENIED)]
    item = item_at(ctx.fw, mtype, msg.seq) if mtype in MISSION_TYPES else None
    if item is None:
        return [_ack(partner, mtype, mavlink.MAV_MISSION_INVALID_SEQUENCE)]
    current = 1 if mtype == MISSION and item.seq == ctx.fw.missions.current else 0
    if legacy:
        scale = 1e-4 if item.frame == mavlink.MAV_FRAME_LOCAL_NED else 1e-7
        frame = {mavlink.MAV_FRAME_GLOBAL_INT: mavlink.MAV_FRAME_GLOBAL,
                 mavlink.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT: mavlink.MAV_FRAME_GLOBAL_RELATIVE_ALT,
                 mavlink.MAV_FRAME_GLOBAL_TERRAIN_ALT_INT: mavlink.MAV_FRAME_GLOBAL_TERRAIN_ALT}.get(item.frame,
                                                                                                     item.frame)
        return [mavlink.MAVLink_mission_item_message(
            partner[0], partner[1], item.seq, frame, item.command, current, item.autocontinue, item.param1,
            item.param2, item.param3, item.param4, item.x * scale, item.y * scale, item.z, mtype)]
    return [mavlink.MAVLink_mission_item_int_message(
        partner[0], partner[1], item.seq, item.frame, item.command, current, item.autocontinue, item.param1,
        item.param2, item.param3, item.param4, item.x, item.y, item.z, mtype)]


def handle_MISSION_REQUEST_INT(ctx: Context, msg: Message) -> list[Message]:
    return _send_item(ctx, msg, legacy=False)


def handle_MISSION_REQUEST(ctx: Context, msg: Message) -> list[Message]:
    return _send_item(ctx, msg, legacy=True)


def handle_MISSION_ACK(ctx: Context, msg: Message) -> list[Message]:
    """A client's ACK ends a download; a non-accepted ACK during an upload cancels it."""
    mtype = getattr(msg, "mission_type", MISSION)
    up = _uploads(ctx).get(mtype)
    if up is not None and up.partner == _sender(msg) and msg.type != mavlink.MAV_MISSION_ACCEPTED:
        del _uploads(ctx)[mtype]
    return []


def handle_MISSION_CLEAR_ALL(ctx: Context, msg: Message) -> list[Message]:
    mtype = getattr(msg, "mission_type", MISSION)
    partner = _sender(msg)
    if mtype not in MISSION_TYPES and mtype != mavlink.MAV_MISSION_TYPE_ALL:
        return [_ack(partner, mtype, mavlink.MAV_MISSION_UNSUPPORTED)]
    if (mtype in _uploads(ctx)) or (mtype == mavlink.MAV_MISSION_TYPE_ALL and _uploads(ctx)):
        return [_ack(partner, mtype, mavlink.MAV_MISSION_ERROR)]       # not while an upload is under way
    types = MISSION_TYPES if mtype == mavlink.MAV_MISSION_TYPE_ALL else (mtype,)
    return _store(ctx, {t: [] for t in types}, partner, mtype, "")


def set_current(ctx: Context, seq: int) -> bool:
    """MISSION_SET_CURRENT / DO_SET_MISSION_CURRENT: jump to ``seq`` (restarting there in AUTO)."""
    fw = ctx.fw
    items = fw.missions.items[MISSION]
    if not fw.missions.first_seq() <= seq < len(items):
        return False
    fw.mission_restart_at(seq)
    ctx.gcs.mission_current_now()
    return True


def handle_MISSION_SET_CURRENT(ctx: Context, msg: Message) -> list[Message]:
    if not set_current(ctx, msg.seq):
        ctx.fw.statustext(SEV_WARNING, f"Mission: no item {msg.seq} to make current")
    return [msg_MISSION_CURRENT(ctx.fw)]


def update(fw: Vehicle, uploads: Uploads) -> None:
    """Resend unanswered requests; abandon stalled uploads (called every loop tick)."""
    now = fw.time_us
    for mtype, up in list(uploads.items()):
        if now - up.last_progress_us > UPLOAD_TIMEOUT_US:
            del uploads[mtype]
            fw.statustext(SEV_WARNING, "Mission upload timed out; the stored plan is unchanged")
            up.channel.send(_ack(up.partner, mtype, mavlink.MAV_MISSION_OPERATION_CANCELLED))
        elif now - up.last_request_us >= REQUEST_TIMEOUT_US:
            up.retries += 1
            up.last_request_us = now
            up.channel.send(_request(up))


HANDLERS = {
    "MISSION_COUNT": handle_MISSION_COUNT,
    "MISSION_WRITE_PARTIAL_LIST": handle_MISSION_WRITE_PARTIAL_LIST,
    "MISSION_ITEM_INT": handle_MISSION_ITEM_INT,
    "MISSION_ITEM": handle_MISSION_ITEM,
    "MISSION_REQUEST_LIST": handle_MISSION_REQUEST_LIST,
    "MISSION_REQUEST_INT": handle_MISSION_REQUEST_INT,
    "MISSION_REQUEST": handle_MISSION_REQUEST,
    "MISSION_ACK": handle_MISSION_ACK,
    "MISSION_CLEAR_ALL": handle_MISSION_CLEAR_ALL,
    "MISSION_SET_CURRENT": handle_MISSION_SET_CURRENT,
}
