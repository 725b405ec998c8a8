"""`underarm.run`: the trace and the summary as the command line writes them."""

import csv
import json
import os
import signal
import threading
import time

import numpy as np
import pytest

import underarm


def test_a_run_gives_the_trace_and_summary_the_cli_writes(scenes, tmp_path):
    run = underarm.run(scenes / "pd_setpoint.toml", out=tmp_path / "out")
    with open(tmp_path / "out" / "trace.csv") as f:
        rows = list(csv.reader(f))
    header, rows = rows[0], rows[1:]
    assert list(run.trace) == header
    assert len(rows) == 2000
    for i, name in enumerate(header):
        column = run.trace[name]
        written = [r[i] for r in rows]
        if column.dtype.kind == "U":
            assert column.tolist() == written, name
        else:
            # ryu writes the shortest text that reads back as the same double.
            assert np.array_equal(column, np.array(written, dtype=float)), name
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert run.summary == summary
    assert run.summary["steps"] == 2000
    assert (tmp_path / "out" / "timeseries.png").exists()


def nan_at_100(m):
    return (float("nan") if m.step >= 100 else 0.0), "engage"


def test_a_nan_torque_raises_diverged_with_the_partial_run(scenes, tmp_path):
    out = tmp_path / "out"
    with pytest.raises(underarm.Diverged, match="commanded a torque of NaN") as e:
        underarm.run(scenes / "pd_setpoint.toml", controller=nan_at_100, out=out)
    d = e.value
    assert (d.code, d.t) == ("bad_torque", 0.1)
    assert len(d.run.trace["tau"]) == 100
    assert d.run.summary["diverged"]
    # Written as `underarm run` writes a run that diverged: the 100 periods before it.
    with open(out / "trace.csv") as f:
        assert len(f.readlines()) == 101


def test_raise_on_diverge_false_returns_the_run(scenes):
    run = underarm.run(scenes / "pd_setpoint.toml", controller=nan_at_100, raise_on_diverge=False)
    assert len(run.trace["tau"]) == 100
    assert run.summary["diverged"]


def test_a_runaway_of_a_builtin_controller_raises_diverged(scenes):
    # 1e6 N m on link 1 (0.6 kg m^2 about joint 1 at most): over 1e4 rad/s within 10 ms.
    scene = underarm.Scene.from_toml(
        'name = "runaway"\nduration = 1.0\n[actuator]\ntorque_limit = 1e6\n'
        '[controller]\nkind = "open_loop"\ntorque = { kind = "step", amplitude = 1e6 }\n'
    )
    with pytest.raises(underarm.Diverged) as e:
        underarm.run(scene)
    assert e.value.code == "runaway"
    assert 0 < len(e.value.run.trace["tau"]) < 10


def test_ctrl_c_stops_a_builtin_controllers_run_at_once_and_writes_nothing(scenes, tmp_path):
    scene = underarm.Scene.load(scenes / "pd_setpoint.toml")
    scene.set("duration", 600.0)  # about 15 minutes of wall time
    out = tmp_path / "out"
    # Python's own Ctrl-C handler, whatever the test runner inherited (a shell's background job
    # starts Python with SIGINT ignored, and Python then keeps it ignored).
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
    start = time.monotonic()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            underarm.run(scene, out=out)
    finally:
        timer.cancel()
        signal.signal(signal.SIGINT, previous)
    # 64 periods between looks: milliseconds; the bound allows a loaded machine.
    assert time.monotonic() - start < 5.0
    assert not out.exists() and not list(tmp_path.iterdir())
