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
