"""Scenes from Python: loading, checking, errors that say where."""

import pytest

import underarm


def test_a_scene_file_loads_and_says_what_it_is(scenes):
    s = underarm.Scene.load(scenes / "pd_setpoint.toml")
    assert s.name == "pd-setpoint"
    assert s.duration == 2.0
    assert s.control_period == 0.001
    assert s.steps == 2000
    assert s.controller_kind == "pd"
    assert "kind = \"pd\"" in s.to_toml()


def test_a_bad_value_is_a_scene_error_naming_file_line_and_key():
    text = 'name = "x"\nduration = 1.0\n[arm.link2]\nmass = -1\n[controller]\nkind = "pd"\nsetpoint = 0\nkp = 1\nkd = 0\n'
    with pytest.raises(underarm.SceneError) as e:
        underarm.Scene.from_toml(text)
    assert e.value.key == "arm.link2.mass"
    assert e.value.line == 4
    assert e.value.file == "<toml>"
    assert "expected a positive number, got -1" in str(e.value)
    assert isinstance(e.value, ValueError)


def test_a_missing_file_is_a_scene_error(tmp_path):
    with pytest.raises(underarm.SceneError, match="cannot read the scene"):
        underarm.Scene.load(tmp_path / "absent.toml")


def test_get_gives_the_value_in_force_and_is_set_whether_the_file_set_it(scenes):
    s = underarm.Scene.load(scenes / "pd_setpoint.toml")
    assert s.get("brake.holding_torque") == 12.0  # brake::Settings' default
    assert not s.is_set("brake.holding_torque")
    assert (s.get("brake.initially"), s.is_set("brake.initially")) == ("holding", True)
    assert s.get("initial.psi") == pytest.approx(3.141592653589793 / 6)  # "pi/6", in rad
    assert s.get("actuator.torque_limit") == 25.0
    assert s.get("plant.engine") == "rapier"
    assert s.get("control_period") == 0.001
    assert s.get("controller.kind") == "pd"
    s.set("brake.holding_torque", 3.0)
    assert (s.get("brake.holding_torque"), s.is_set("brake.holding_torque")) == (3.0, True)


def test_a_scene_without_a_brake_has_no_brake_values():
    s = underarm.Scene.from_toml('name = "x"\nduration = 1.0\n')
    assert s.get("brake.holding_torque") is None and not s.is_set("brake")
    assert s.get("sensors.phi_counts_per_rev") == 200000


def dotted(table, prefix=""):
    """A TOML table's values by dotted key."""
    for k, v in table.items():
        if isinstance(v, dict):
            yield from dotted(v, f"{prefix}{k}.")
        else:
            yield f"{prefix}{k}", v


def test_every_key_a_file_writes_out_reads_back_as_written(scenes):
    import tomllib

    path = scenes / "open_loop_sine.toml"  # every table written out
    written = dict(dotted(tomllib.loads(path.read_text())))
    s = underarm.Scene.load(path)
    checked = [k for k in written if not k.startswith("controller.")]
    assert len(checked) == 26
    for key in checked:
        assert s.is_set(key), key
        assert s.get(key) == written[key], key


def test_keys_a_file_leaves_out_read_as_the_defaults_docs_scenes_md_gives():
    s = underarm.Scene.from_toml('name = "bare"\nduration = 1.0\n[brake]\n')
    defaults = {
        "control_period": 0.001, "seed": 0,
        "arm.link1.length": 0.3, "arm.link1.mass": 1.0, "arm.link1.com": 0.15,
        "arm.link1.inertia": 0.4675, "arm.link2.inertia": 0.0075,
        "arm.joint1.viscous": 0.0, "arm.joint1.rotor_inertia": 0.0, "arm.joint2.mode": "free",
        "brake.holding_torque": 12.0, "brake.release_lag": 0.015, "brake.engage_lag": 0.035,
        "brake.initially": "released",
        "actuator.torque_limit": 25.0, "actuator.delay": 0, "actuator.torque_lag": 0.0,
        "sensors.phi_counts_per_rev": 200000, "sensors.psi_counts_per_rev": 24000,
        "sensors.phi_count_phase": 0.5, "sensors.lowpass_hz": 0.0, "sensors.phi_encoder": "link",
        "initial.psi": 0.0, "plant.engine": "rapier", "plant.substeps": 1,
        "plant.solver_iterations": 4, "output.dir": None, "output.plots": True,
        "output.animation": False, "output.trace_every": 1,
    }
    for key, value in defaults.items():
        assert not s.is_set(key), key
        got = s.get(key)
        assert got == value and type(got) is type(value), key
