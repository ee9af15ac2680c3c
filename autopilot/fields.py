"""Integer fields of the wire formats the firmware writes (MAVLink messages, DataFlash log records)."""

from __future__ import annotations


def saturate(value: float, bits: int, signed: bool = True) -> int:
    """``value`` rounded and saturated to an integer field of ``bits`` bits (a crash's accelerations, a runaway
    speed must reach the field as its limit, never stop the message or the record); NaN gives 0."""
    lo, hi = (-(1 << (bits - 1)), (1 << (bits - 1)) - 1) if signed else (0, (1 << bits) - 1)
    if value != value:
        return 0
    return lo if value <= lo else hi if value >= hi else int(round(value))
