"""Durable changes: a parameter or a flight plan is applied at once and acknowledged once it is saved.

The HAL's stores (:class:`autopilot.hal.Storage`, :class:`autopilot.hal.MissionStorage`) either save at
once (``asynchronous`` false: :class:`autopilot.hal.MemoryStorage`, raising OSError when they cannot) or
in the background (the simulator's files: they report ``(token, error)`` from ``finished()``).  Either way
the caller's ``done(error)`` runs in the firmware loop, after the save, with ``None`` or why it failed:
only then is the change acknowledged, so a value the ground station saw accepted survives a restart.  The
change itself is in memory from the message that made it (as AP_Param and AP_Mission, whose storage
writes catch up in the background), so a request that follows always sees it; a change the disk refused
goes back to what the disk holds.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

Done = Callable[[str | None], None]


class Persistence:
    def __init__(self) -> None:
        self._next_token = 0
        self._waiting: dict[int, Done] = {}
        self._async_stores: list[Any] = []

    @property
    def pending(self) -> int:
        """Saves submitted and not yet reported."""
        return len(self._waiting)

    def save(self, store: Any, method: str, payload: object, done: Done) -> None:
        """``store.<method>(payload)``, then ``done(error)`` once durable (or not)."""
        save = getattr(store, method)
        if not getattr(store, "asynchronous", False):
            try:
                save(payload)
                error = None
            except OSError as exc:
                error = f"{exc.strerror or exc}"
            done(error)
            return
        token = self._next_token
        self._next_token += 1
        self._waiting[token] = done
        if store not in self._async_stores:
            self._async_stores.append(store)
        try:
            save(payload, token)
        except (OSError, RuntimeError) as exc:
            del self._waiting[token]
            done(str(exc))

    @property
    def busy(self) -> bool:
        """A save is under way (:meth:`poll` has callbacks to run when it finishes)."""
        return bool(self._waiting)

    def poll(self) -> int:
        """Run the callbacks of the saves that have finished; returns how many ran."""
        if not self._waiting:
            return 0
        ran = 0
        for store in self._async_stores:
            for token, error in store.finished():
                done = self._waiting.pop(token, None)
                if done is not None:
                    done(error)
                    ran += 1
        return ran


def reject_stored(store: object, why: str, warnings: list[str]) -> None:
    """A saved copy the firmware's validators refuse: the store keeps it aside (never overwritten) and
    says so when it can, else ``why`` joins ``warnings``."""
    set_aside = getattr(store, "set_aside", None)
    if set_aside is not None:
        set_aside(why)
    else:
        warnings.append(why)
