"""Parameters.cpp and AP_Param's saving: the saved parameters loaded at boot (validated as a PARAM_SET),
values applied at once and acknowledged once saved (PARAM_SET's durability), flight plans likewise,
and the MAVLink signing key kept with its timestamp (GCS_Signing)."""

from __future__ import annotations

from collections.abc import Mapping

from autopilot.copter.vehicle import Copter
from autopilot.mavlink import signing
from autopilot.mission import FENCE, MISSION, RALLY, MissionItem, rally_item
from autopilot.params import ParameterError, ParamReader
from autopilot.persistence import Done, reject_stored
from autopilot.severity import SEV_WARNING


class SavedState:
    """What the vehicle keeps between boots, and the changes on their way there."""

    def __init__(self, fw: Copter) -> None:
        self.fw = fw
        self._param_pending: dict[str, float | int] = {}      # applied, being saved
        self._plan_pending: dict[int, list[MissionItem]] = {}              # mission type -> items being saved
        self._saved_view: dict[str, float | int] = {}         # what the eeprom holds (loaded, then saved)
        self._fence_total: int | None = None                  # FENCE_TOTAL as last followed (None: not yet)

    # --- parameters -----------------------------------------------------------
    def load_params(self) -> None:
        """Saved values go through the same validation as a PARAM_SET; one refused value makes the whole
        file suspect: it is set aside and the vehicle starts at its defaults.  Names this version does not
        have are ignored with a warning (ArduPilot does the same after an upgrade)."""
        fw = self.fw
        saved = fw.storage.load()
        unknown = sorted(n for n in saved if n not in fw.params)
        for name in unknown:
            fw.boot_messages.append(f"Saved parameter {name} is unknown here: ignored")
        try:
            known = {n: v for n, v in saved.items() if n in fw.params}
            fw.params.update(known)
            self._saved_view = {n: fw.params[n] for n in known}
        except ParameterError as exc:
            reject_stored(fw.storage, f"saved parameters not loaded ({exc}); starting at the defaults",
                          fw.boot_messages)

    def _saved_values(self) -> dict[str, float | int]:
        """What the eeprom should hold: what it holds, with the pending PARAM_SETs, less the defaults.
        Values changed in memory only (DO_FENCE_ENABLE's FENCE_ENABLE, as in ArduPilot) are not saved."""
        p = self.fw.params
        values = {**self._saved_view, **self._param_pending}
        return {n: v for n, v in values.items() if v != p.spec(n).default}

    def save_params(self, done: Done | None = None) -> None:
        """Write :meth:`_saved_values` to storage (the eeprom); ``done(error)`` after."""
        fw = self.fw
        fw.persistence.save(fw.storage, "save", self._saved_values(), done or self._log_save_error)

    def _log_save_error(self, error: str | None) -> None:
        if error is not None:
            self.fw.statustext(SEV_WARNING, f"Parameters not saved: {error}")

    def param_pending(self, name: str) -> bool:
        return name in self._param_pending

    def set_params_durably(self, values: Mapping[str, float | int], done: Done) -> None:
        """Apply the values at once (validated here, all or none) and save them (one save); ``done(error)``
        runs once the save is durable (None) or has failed (why).  As AP_Param's set_and_save: a request
        that follows sees the new values whatever the disk's speed; the acknowledgement waits for the
        disk, and a value the disk refused goes back to what it holds."""
        fw = self.fw
        values = {name: fw.params.spec(name).coerce(v) for name, v in values.items()}
        before = {name: fw.params[name] for name in values}
        self._param_pending.update(values)
        fw.params.update(values)
        for name in values:
            fw.logger.param(fw, name)

        def finished(error: str | None) -> None:
            for name, value in values.items():
                if self._param_pending.get(name) == value:
                    del self._param_pending[name]
                    if error is None:
                        self._saved_view[name] = value
                    elif fw.params[name] == value:          # not overtaken by a later set: back to the disk's
                        fw.params.set(name, self._saved_view.get(name, before[name]))
                        fw.logger.param(fw, name)
            if error is not None:
                self.save_params(lambda e: None)     # the disk must not keep what memory refused (said once)
            done(error)

        self.save_params(finished)

    # --- flight plans -----------------------------------------------------------
    def store_plans(self, plans: dict[int, list[MissionItem]], done: Done) -> None:
        """Make flight plans (mission type -> items) current at once and save them; ``done(error)`` once
        durable or failed.  As AP_Mission over StorageManager: a request that follows (MISSION_REQUEST_LIST
        after MISSION_CLEAR_ALL) sees the new plan; a plan the disk refused gives way to the stored one."""
        fw = self.fw
        missions = fw.missions
        store = missions.storage
        before = {t: list(missions.items[t]) for t in plans}
        home_before = missions.home_written
        for t, items in plans.items():
            missions.replace(t, items)
        if plans.get(MISSION) == []:
            missions.home_written = False             # cleared: no home item until home is written again
        if store is None:
            done(None)
            return
        self._plan_pending.update(plans)

        def finished(error: str | None) -> None:
            for t, items in plans.items():
                if self._plan_pending.get(t) is items:
                    del self._plan_pending[t]
                    if error is not None:
                        missions.replace(t, before[t])
                        if t == MISSION:
                            missions.home_written = home_before
            if error is not None:
                fw.persistence.save(store, "save_missions", missions.snapshot(), lambda e: None)
            done(error)

        fw.persistence.save(store, "save_missions", missions.snapshot(), finished)

    def follow_point_totals(self, params: ParamReader) -> None:
        """RALLY_TOTAL and FENCE_TOTAL as AP_Rally and AC_PolyFence_loader keep them (a parameter
        subscription): RALLY_TOTAL set truncates the rally points or adds unset ones (latitude and longitude 0,
        which RALLY_POINT then writes); FENCE_TOTAL set to 0 from another value clears the fence.  At boot the
        stored rally points set RALLY_TOTAL (a plan saved before it existed keeps its points)."""
        fw = self.fw
        rally_total, fence_total = max(0, int(params["RALLY_TOTAL"])), int(params["FENCE_TOTAL"])
        rally = fw.missions.items[RALLY]
        if self._fence_total is None:                        # the first call, at boot
            self._fence_total = fence_total
            if rally_total != len(rally):
                fw.set_params_durably({"RALLY_TOTAL": len(rally)}, lambda error: None)
            return
        if rally_total != len(rally):
            extra = [rally_item(seq, 0, 0, 0.0) for seq in range(len(rally), rally_total)]
            self.store_plans({RALLY: list(rally[:rally_total]) + extra}, lambda error: None)
        if fence_total != self._fence_total:
            self._fence_total = fence_total
            if fence_total == 0 and fw.missions.items[FENCE]:
                self.store_plans({FENCE: []}, lambda error: None)

    # --- MAVLink signing ------------------------------------------------------------
    def load_signing_key(self, given: bytes | None) -> None:
        """The stored key (or ``given``, the command line's) active from boot."""
        fw = self.fw
        stored = fw.key_storage.load_key() if fw.key_storage is not None else None
        # ArduPilot restarts a minute past the stored timestamp (saved every 30 s): no replay window
        ts = stored[1] + signing.ONE_MINUTE if stored else 0
        ts = max(ts, signing.timestamp_of(fw.unix_epoch_us))
        key = given if given is not None else (stored[0] if stored else None)
        if key is not None:
            fw.gcs.signing.activate(key, ts)
            if fw.gcs.signing.active:
                fw.boot_messages.append("MAVLink signing on: unsigned messages are refused"
                                        + (" (key from the command line)" if given is not None else ""))

    def setup_signing(self, key: bytes, timestamp: int) -> None:
        """SETUP_SIGNING: save the key, then sign with it (all zeros and timestamp 0: signing off)."""
        fw = self.fw

        def saved(error: str | None) -> None:
            if error is not None:
                fw.statustext(SEV_WARNING, f"Signing key not saved ({error}); signing unchanged")
                return
            fw.gcs.signing.activate(key, timestamp)
            fw.gcs.heartbeat_now()
        if fw.key_storage is None:
            saved(None)
        else:
            fw.persistence.save(fw.key_storage, "save_key", (key, timestamp), saved)

    def save_signing_key(self) -> None:
        """Save the current key with its timestamp (every 30 s, so a restart cannot reopen old timestamps)."""
        fw = self.fw
        s = fw.gcs.signing
        if fw.key_storage is not None and s.key is not None:
            fw.persistence.save(fw.key_storage, "save_key", (s.key, s.timestamp), lambda error: None)
