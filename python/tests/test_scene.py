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
