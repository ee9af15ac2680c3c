import math

import pytest

from autopilot.params import (
    MAX_NAME_LEN,
    NonFiniteValueError,
    ParameterFileError,
    ParameterRegistry,
    ParameterValueError,
    UnknownParameterError,
    load_specs,
    to_float32,
)


@pytest.fixture
def reg():
    return ParameterRegistry.from_defaults()


def test_defaults_load_with_arducopter_names(reg):
    for name in ("ATC_RAT_RLL_P", "ATC_RAT_RLL_I", "ATC_RAT_RLL_D", "ATC_RAT_RLL_IMAX", "ATC_ANG_RLL_P",
                 "ATC_RAT_PIT_P", "ATC_ANG_PIT_P", "ATC_RAT_YAW_P", "ATC_ANG_YAW_P", "PSC_POSXY_P", "PSC_VELXY_P",
                 "PSC_POSZ_P", "PSC_VELZ_P", "PSC_ACCZ_P", "PSC_ACCZ_I", "ANGLE_MAX", "FRAME_TYPE"):
        assert name in reg
    for name in reg.names():
        assert len(name) <= MAX_NAME_LEN
        spec = reg.spec(name)
        assert spec.description and spec.min <= reg[name] <= spec.max


def test_set_validates_and_rejections_leave_the_old_value(reg):
    old = reg["ATC_RAT_RLL_P"]
    version = reg.version
    for bad in (math.nan, math.inf, -math.inf, 1e39, "fast", None, True):
        with pytest.raises(ParameterValueError):
            reg.set("ATC_RAT_RLL_P", bad)
        assert reg["ATC_RAT_RLL_P"] == old
    for bad in (math.nan, 1e39):
        with pytest.raises(NonFiniteValueError):          # the kind a PARAM_SET ignores without a reply
            reg.set("ATC_RAT_RLL_P", bad)
    assert reg.version == version
    with pytest.raises(UnknownParameterError):
        reg.set("NO_SUCH_PARAM", 1.0)
    assert reg["ANGLE_MAX"] == 3000


def test_values_are_stored_as_ap_param_set_float_stores_them(reg):
    """Asked of ArduCopter SITL: FLTMODE1 (INT8) 300 -> 127, -300 -> -128, 2.7 -> 2, -2.7 -> -2, 40 (beyond
    its documented 0..29) -> 40; ATC_RAT_RLL_P 5.0 and -1.0 (beyond 0.01..0.5) stored as sent."""
    for sent, stored in ((300.0, 127), (-300.0, -128), (2.7, 2), (-2.7, -2), (40.0, 40), (2.9999999, 3), (7, 7)):
        assert reg.set("FLTMODE1", sent) == stored and reg["FLTMODE1"] == stored
        assert isinstance(reg["FLTMODE1"], int)
    for sent in (-1.0, 50.0, 9.999999680285692e37):
        assert reg.set("ATC_RAT_RLL_P", sent) == to_float32(sent)
        assert not reg.spec("ATC_RAT_RLL_P").in_documented_range(sent)
    assert reg.set("LOG_BITMASK", 3e9) == 2**31 - 1            # INT32 (ArduCopter SITL aborts on this one)
    assert reg.set("ANGLE_MAX", 9000) == 9000


def test_stored_values_are_exact_float32_and_ints(reg):
    stored = reg.set("ATC_RAT_RLL_P", 0.1)
    assert stored == to_float32(0.1) and stored != 0.1
    assert reg["ATC_RAT_RLL_P"] == stored
    assert reg.set("ANGLE_MAX", 4500.0) == 4500 and isinstance(reg["ANGLE_MAX"], int)
    v = reg.version
    reg.set("ANGLE_MAX", 4500)
    assert reg.version == v          # unchanged value: no new version


def test_update_is_atomic(reg):
    before = reg.values()
    with pytest.raises(ParameterValueError):
        reg.update({"ATC_RAT_RLL_P": 1.0, "ANGLE_MAX": math.nan})
    assert reg.values() == before


def test_index_lookup_is_stable(reg):
    names = reg.names()
    assert [reg.name_at(i) for i in range(len(reg))] == names
    assert reg.index(names[3]) == 3
    with pytest.raises(UnknownParameterError):
        reg.name_at(len(reg))


@pytest.mark.parametrize("text,message", [
    ("params: {TOO_LONG_NAME_FOR_MAV: {type: REAL32, default: 1, min: 0, max: 2, description: x}}", "16"),
    ("params: {A: {type: REAL64, default: 1, min: 0, max: 2, description: x}}", "REAL64"),
    ("params: {A: {type: REAL32, default: 5, min: 0, max: 2, description: x}}", "default"),
    ("params: {A: {type: REAL32, default: 1, min: 0, max: 2}}", "description"),
    ("params: {A: {type: INT8, default: 1, min: 0, max: 300, description: x}}", "INT8"),
    ("params: [1, 2", "YAML"),
    ("bogus: 1", "bogus"),
    # the declared schema: no unknown key, the declared types (a YAML boolean is no number)
    ("params: {A: {type: REAL32, default: 1, min: 0, max: 2, description: x, descripton: y}}", "descripton"),
    ("params: {A: {type: REAL32, default: true, min: 0, max: 2, description: x}}", "default: True is not a number"),
    ("params: {A: {type: REAL32, default: 1, min: 0, max: 2, description: 5}}", "description: 5 is not a str"),
    ("pid_groups: {X_P: {description: x, P: {default: 1, dflt: 2}}}", "X_P: P: unknown keys"),
    ("pid_groups: {X_P: {unit_in: m}}", "missing description"),
    ("params: 3", "params: 3 is not a dict"),
])
def test_bad_definition_files_name_file_and_key(text, message):
    with pytest.raises(ParameterFileError, match=message) as exc:
        load_specs("params/broken.yaml", text)
    assert "params/broken.yaml" in str(exc.value)


def test_pid_groups_expand_to_arducopter_suffixes():
    specs = load_specs("x.yaml", "pid_groups: {ATC_RAT_RLL: {description: roll, unit_in: rad/s, unit_out: rad/s^2, P: 2}}")
    names = [s.name for s in specs]
    assert names == ["ATC_RAT_RLL_" + t for t in ("P", "I", "D", "FF", "IMAX", "FLTD")]
    assert specs[0].default == 2.0 and specs[0].type == "REAL32"


def test_a_subscription_runs_first_then_only_when_a_name_it_read_changes(reg):
    seen = []
    sub = reg.subscribe(lambda p: seen.append((p["FENCE_ENABLE"], p["FENCE_RADIUS"])))
    assert sub.apply() and seen == [(0, reg["FENCE_RADIUS"])]
    assert sub.names == {"FENCE_ENABLE", "FENCE_RADIUS"}
    assert not sub.apply()                                   # nothing changed
    reg.set("ATC_RAT_RLL_P", 0.2)                            # a name it does not read
    assert not sub.apply() and len(seen) == 1
    reg.set("FENCE_RADIUS", 120.0)
    reg.set("FENCE_RADIUS", 130.0)                           # two changes, one run
    assert sub.apply() and seen[-1] == (0, 130.0) and len(seen) == 2
    reg.set("FENCE_RADIUS", 130.0)                           # the same value is no change
    assert not sub.apply()


def test_a_subscription_watches_what_it_read_last_time(reg):
    # a name read only under a condition is watched from the run that read it
    def apply(p):
        if p["FENCE_ENABLE"]:
            p["FENCE_ALT_MAX"]
    sub = reg.subscribe(apply)
    sub.apply()
    assert sub.names == {"FENCE_ENABLE"}
    reg.set("FENCE_ALT_MAX", 50.0)
    assert not sub.apply()
    reg.set("FENCE_ENABLE", 1)
    assert sub.apply() and sub.names == {"FENCE_ENABLE", "FENCE_ALT_MAX"}
    reg.set("FENCE_ALT_MAX", 60.0)
    assert sub.apply()
    sub.cancel()
    reg.set("FENCE_ALT_MAX", 70.0)
    assert not sub.apply()


def test_a_refused_value_marks_no_subscription(reg):
    sub = reg.subscribe(lambda p: p["FENCE_RADIUS"])
    sub.apply()
    with pytest.raises(ParameterValueError):
        reg.set("FENCE_RADIUS", float("nan"))
    with pytest.raises(ParameterValueError):
        reg.update({"FENCE_RADIUS": 100.0, "FENCE_ENABLE": math.inf})   # all validated first: nothing stored
    assert not sub.apply()


def test_the_shipped_parameters_are_found_in_a_checkout_that_is_not_installed(monkeypatch):
    from importlib import resources

    from autopilot import params

    def not_installed(name):
        raise ModuleNotFoundError(f"No module named {name!r}")

    installed = params.default_spec_files()
    monkeypatch.setattr(resources, "files", not_installed)
    assert params.shipped_data().name == "params"
    assert params.default_spec_files() == installed


def test_centi_unit_parameters_read_scaled_and_others_refuse(reg):
    reg.set("WPNAV_SPEED", 750)                               # cm/s
    assert reg.scaled("WPNAV_SPEED") == pytest.approx(7.5)
    assert reg.scaled("ANGLE_MAX") == pytest.approx(reg["ANGLE_MAX"] * 0.01)   # cdeg -> deg
    with pytest.raises(ValueError, match="not a centi-unit"):
        reg.scaled("ATC_RAT_RLL_P")


def test_the_types_are_arducopters():
    """Each parameter ArduCopter SITL also has carries its type there (the list read off the binary with
    PARAM_REQUEST_LIST, kept in tests/data): a ground station shows and sends the same thing."""
    import json
    from pathlib import Path

    theirs = json.loads((Path(__file__).parent / "data" / "arducopter_param_types.json").read_text())["types"]
    reg = ParameterRegistry.from_defaults()
    shared = [n for n in reg.names() if n in theirs]
    assert len(shared) > 150
    assert {n: reg.spec(n).mav_type for n in shared} == {n: theirs[n] for n in shared}
