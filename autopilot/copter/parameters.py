"""Parameters.cpp and AP_Param's saving: the saved parameters loaded at boot (validated as a PARAM_SET),
values saved before they are applied (PARAM_SET's durability), flight plans saved before they become current,
and the MAVLink signing key kept with its timestamp (GCS_Signing)."""

from __future__ import annotations

from collections.abc import Mapping

from autopilot.copter.vehicle import Copter
from autopilot.mavlink import signing
from autopilot.mission import MissionItem
from autopilot.params import ParameterError
from autopilot.persistence import Done, reject_stored
from autopilot.severity import SEV_WARNING


class SavedState:
    """What the vehicle keeps between boots, and the changes on their way there."""

    def __init__(self, fw: Copter) -> None:
        self.fw = fw
        self._param_pending: dict[str, float | int] = {}      # validated, being saved, not yet applied
        self._plan_pending: dict[int, list[MissionItem]] = {}              # mission type -> items being saved
        self._saved_view: dict[str, float | int] = {}         # what the eeprom holds (loaded, then saved)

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
        """Save the values (validated here, all or none: one save) and only then apply them; ``done(error)``
        runs after, with None when they are applied, or why they were not saved (memory then unchanged)."""
        fw = self.fw
        values = {name: fw.params.spec(name).coerce(v) for name, v in values.items()}
        self._param_pending.update(values)

        def finished(error: str | None) -> None:
            for name, value in values.items():
                if self._param_pending.get(name) == value:
                    del self._param_pending[name]
            if error is None:
                for name, value in values.items():
                    fw.params.set(name, value)
                    self._saved_view[name] = value
                    fw.logger.param(fw, name)
            else:
                self.save_params(lambda e: None)     # the disk must not keep what memory refused (said once)
            done(error)

        self.save_params(finished)

    # --- flight plans -----------------------------------------------------------
    def store_plans(self, plans: dict[int, list[MissionItem]], done: Done) -> None:
        """Save flight plans (mission type -> items) and only then make them current; ``done(error)``."""
        fw = self.fw
        missions = fw.missions
        store = missions.storage
        if store is None:
            for t, items in plans.items():
                missions.replace(t, items)
            done(None)
            return
        self._plan_pending.update(plans)

        def finished(error: str | None) -> None:
            for t, items in plans.items():
                if self._plan_pending.get(t) is items:
                    del self._plan_pending[t]
                if error is None:
                    missions.replace(t, items)
            if error is not None:
                fw.persistence.save(store, "save_missions", missions.snapshot(self._plan_pending), lambda e: None)
            done(error)

        fw.persistence.save(store, "save_missions", missions.snapshot(self._plan_pending), finished)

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
