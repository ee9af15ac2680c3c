"""Rate limits: a token bucket, and a bounded table of per-reason limits.

They never read a clock: callers pass ``now_us`` -- the firmware its simulated time, the simulator's
transports the wall clock (what a flood costs is wall time).
"""

from __future__ import annotations

import re


class TokenBucket:
    """``rate`` tokens a second, at most ``burst`` saved up; :meth:`take` spends one if there is one."""

    def __init__(self, rate: float, burst: float, now_us: int = 0):
        if not (rate > 0 and burst >= 1):
            raise ValueError(f"token bucket needs rate > 0 and burst >= 1, got {rate!r}, {burst!r}")
        self.rate, self.burst = rate, float(burst)
        self.tokens = float(burst)
        self._t_us = now_us
        self.refused = 0

    def take(self, now_us: int, n: float = 1.0) -> bool:
        """Spend ``n`` tokens if there are that many (True), else spend none (False)."""
        if now_us > self._t_us:
            self.tokens = min(self.burst, self.tokens + (now_us - self._t_us) * 1e-6 * self.rate)
        self._t_us = max(self._t_us, now_us)
        if self.tokens >= n:
            self.tokens -= n
            return True
        self.refused += 1
        return False

    def refund(self, n: float) -> None:
        """Give back what a :meth:`take` reserved and did not use."""
        self.tokens = min(self.burst, self.tokens + n)


_NUMBER = re.compile(r"-?\d+(\.\d+)?(e[-+]?\d+)?")


class ReasonLimiter:
    """At most one event per ``interval_us`` for each reason, for at most ``max_reasons`` reasons.

    A reason is its text with the numbers taken out, so texts that differ only in a value ("target 51 km
    away", "target 52 km away") share one limit; the table forgets its oldest reason when full.
    """

    def __init__(self, interval_us: int, max_reasons: int = 32):
        self.interval_us = interval_us
        self.max_reasons = max_reasons
        self._last: dict[str, int] = {}

    def allow(self, text: str, now_us: int) -> bool:
        key = _NUMBER.sub("#", text)
        last = self._last.get(key)
        if last is not None and now_us - last < self.interval_us:
            return False
        self._last.pop(key, None)
        self._last[key] = now_us
        while len(self._last) > self.max_reasons:
            del self._last[next(iter(self._last))]
        return True

    def __len__(self) -> int:
        return len(self._last)
