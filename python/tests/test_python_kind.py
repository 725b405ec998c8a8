"""`kind = "python"`: a controller written in Python named in a scene, run by every tool
(`python -m underarm`, `underarm.run`, `underarm.sweep`) with the same results."""

import csv
import functools
import importlib.util
import json
import subprocess
import sys

import pytest

import underarm

CONTROLLERS = '''
def pd(m, kp, kd, setpoint):
    # control/src/pd.rs: kp * (phi_d - phi) - kd * phi_dot, in that order.
    return kp * (setpoint - m.phi) - kd * m.phi_dot, "engage"


class Pd:
    """The same PD as a class: one instance a run, its keys given to it."""

    def __init__(self, kp, kd, setpoint):
        self.kp, self.kd, self.setpoint = kp, kd, setpoint
        self.resets = 0

    def reset(self):
        self.resets += 1

    def step(self, m):
        assert self.resets == 1
        return pd(m, self.kp, self.kd, self.setpoint)
'''

SCENE = '''name = "py-pd"
duration = 0.5

[brake]
initially = "holding"

[initial]
psi = "pi/6"

[controller]
kind = "python"
callable = "{callable}"
kp = 60.0
kd = 8.0
setpoint = 1.0
'''

SWEEP = '''
[sweep]
grid = { "controller.kp" = [20.0, 60.0] }
'''


@pytest.fixture
def study(tmp_path):
    """A study folder: the controllers' module and a scene naming `callable`."""
    (tmp_path / "my_controllers.py").write_text(CONTROLLERS)

    def scene(callable="my_controllers:pd", sweep=False):
        path = tmp_path / f"{callable.replace(':', '_')}{'_sweep' if sweep else ''}.toml"
        path.write_text(SCENE.format(callable=callable) + (SWEEP if sweep else ""))
        return path

    return scene


def module(path):
    spec = importlib.util.spec_from_file_location("my_controllers_here", path)
    m = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(m)
    return m


def cli(*args, cwd):
    """`python -m underarm ARGS`, its status and output."""
    return subprocess.run(
        [sys.executable, "-m", "underarm", *map(str, args)],
        cwd=cwd, capture_output=True, text=True, timeout=600,
    )


def files(folder):
    """Every file's bytes, `summary.json` less its wall time."""
    out = {}
    for f in sorted(folder.iterdir()):
        data = f.read_bytes()
        if f.name == "summary.json":
            summary = json.loads(data)
            summary.pop("wall_time_s")
            data = summary
        out[f.name] = data
    return out


def test_the_command_line_and_underarm_run_write_the_same_files(study, tmp_path):
    scene = study()
    done = cli("run", scene, "--out", tmp_path / "cli", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    pd = module(tmp_path / "my_controllers.py").pd
    given = functools.partial(pd, kp=60.0, kd=8.0, setpoint=1.0)
    run = underarm.run(scene, controller=given, out=tmp_path / "api")
    written = files(tmp_path / "cli")
    assert {"trace.csv", "summary.json", "timeseries.png"} <= set(written)
    assert written == files(tmp_path / "api")
    assert run.summary["controller"] == "python"
    # The scene's own controller through the bindings: the same run again.
    assert underarm.run(scene).trace["tau"].tobytes() == run.trace["tau"].tobytes()


def test_a_class_is_instantiated_with_the_keys_and_reset_for_each_run(study, tmp_path):
    by_class = underarm.run(study("my_controllers:Pd")).trace
    by_function = underarm.run(study()).trace
    assert by_class["tau"].tobytes() == by_function["tau"].tobytes()


def test_a_sweep_of_a_python_controller_is_the_runs_it_is_made_of(study, tmp_path):
    scene = study(sweep=True)
    done = cli("sweep", scene, "--out", tmp_path / "sweep", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    text = (tmp_path / "sweep" / "summary.csv").read_text()
    assert text == underarm.sweep(scene).to_csv()
    rows = list(csv.DictReader(text.splitlines()))
    assert [float(r["controller.kp"]) for r in rows] == [20.0, 60.0]
    pd = module(tmp_path / "my_controllers.py").pd
    for row in rows:
        kp = float(row["controller.kp"])
        point = underarm.Scene.load(scene)
        point.set("controller.kp", kp)
        run = underarm.run(point, controller=functools.partial(pd, kp=kp, kd=8.0, setpoint=1.0))
        assert row["status"] == "ok"
        assert float(row["peak_torque"]) == run.summary["peak_torque"], kp
        assert float(row["brake_slipped"]) == run.summary["brake_slipped"], kp
        assert float(row["diverged"]) == (run.summary["diverged"] is not None), kp
    # The Python PD is the built-in one to the last bit: so is the sweep's table, but for the
    # built-in's aim (its set point) and the final error from it, which the function has not.
    builtin = scene.read_text().replace('kind = "python"\ncallable = "my_controllers:pd"\n',
                                        'kind = "pd"\nhold = true\n')
    assert 'kind = "pd"' in builtin
    table = list(csv.DictReader(underarm.sweep(underarm.Scene.from_toml(builtin)).to_csv().splitlines()))
    assert all(r.pop("aim_error.phi") for r in table)
    assert table == rows


def test_check_reads_the_python_kind_and_names_a_bad_callable(study, tmp_path):
    assert cli("check", study(), cwd=tmp_path).returncode == 0
    bad = study("my_controllers:absent")
    done = cli("check", bad, cwd=tmp_path)
    assert done.returncode != 0
    assert "controller.callable" in done.stderr and "absent" in done.stderr
    with pytest.raises(underarm.SceneError) as e:
        underarm.Scene.load(study("no_such_module:pd"))
    assert e.value.key == "controller.callable"
    assert e.value.line == 12
    assert "no_such_module" in str(e.value)


def test_an_exception_in_a_scene_controller_stops_the_command_with_its_traceback(tmp_path):
    (tmp_path / "boom.py").write_text(
        "def step(m):\n    if m.step == 100:\n        raise RuntimeError('boom at 100')\n"
        "    return 0.0, 'release'\n"
    )
    scene = tmp_path / "boom.toml"
    scene.write_text('name = "boom"\nduration = 0.5\n[controller]\nkind = "python"\n'
                     'callable = "boom:step"\n')
    done = cli("run", scene, "--out", tmp_path / "out", cwd=tmp_path)
    assert done.returncode != 0
    assert "RuntimeError: boom at 100" in done.stderr
    assert "step 100" in done.stderr
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["python_error"] == "at step 100: RuntimeError: boom at 100"
    assert "commanded a torque of NaN" in summary["diverged"]
    with pytest.raises(RuntimeError, match="boom at 100") as e:
        underarm.run(scene)
    assert e.value.step == 100


def test_a_scene_without_a_controller_runs_the_one_given(scenes, tmp_path):
    text = (scenes / "pd_setpoint.toml").read_text()
    text = text[: text.index("[controller]")]
    scene = underarm.Scene.from_toml(text)
    assert "[controller]" not in scene.to_toml()
    assert scene.controller_kind == "external" and not scene.is_set("controller.kind")
    run = underarm.run(scene, controller=lambda m: (60.0 * (1.0 - m.phi) - 8.0 * m.phi_dot, "engage"))
    builtin = underarm.run(scenes / "pd_setpoint.toml")
    assert run.trace["phi"].tobytes() == builtin.trace["phi"].tobytes()
    with pytest.raises(underarm.PlanRefused, match="no \\[controller\\]"):
        underarm.run(scene)
    path = tmp_path / "no_controller.toml"
    path.write_text(text)
    assert underarm.Scene.load(path).controller_kind == "external"
