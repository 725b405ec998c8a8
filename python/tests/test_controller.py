"""A controller written in Python, called inside the Rust control loop."""

import numpy as np
import pytest

import underarm

# trace.csv's fixed columns, `t` through `brake_state`.
FIXED = [
    "t", "phi", "psi", "phi_dot", "psi_dot", "phi_meas", "psi_meas", "phi_dot_meas",
    "psi_dot_meas", "tau_cmd", "tau", "brake_cmd", "brake_state",
]


def test_a_python_pd_gives_the_builtin_pd_trace_to_the_last_bit(scenes):
    scene = underarm.Scene.load(scenes / "pd_setpoint.toml")
    assert scene.get("controller.setpoint") == "1 rad"
    kp, kd, setpoint = scene.get("controller.kp"), scene.get("controller.kd"), 1.0

    def pd(m):
        # control/src/pd.rs: kp * (phi_d - phi) - kd * phi_dot, in that order.
        return kp * (setpoint - m.phi) - kd * m.phi_dot, "engage"

    builtin = underarm.run(scene).trace
    python = underarm.run(scene, controller=pd).trace
    for c in FIXED:
        assert builtin[c].dtype == python[c].dtype, c
        assert builtin[c].tobytes() == python[c].tobytes(), c
    assert np.ptp(python["phi"]) > 0.5, "the arm moved"


def test_an_object_controller_is_reset_then_stepped_with_the_measurements(scenes):
    class Recorder:
        def __init__(self):
            self.resets, self.seen = 0, []

        def reset(self):
            self.resets += 1

        def step(self, m):
            self.seen.append((m.step, m.t, m.phi, m.psi, m.phi_dot, m.psi_dot))
            return 0.0, "release"

    c = Recorder()
    run = underarm.run(scenes / "pd_setpoint.toml", controller=c)
    assert c.resets == 1
    assert len(c.seen) == run.summary["steps"] == 2000
    seen = np.array(c.seen)
    assert np.array_equal(seen[:, 0], np.arange(2000))
    for i, col in enumerate(["t", "phi_meas", "psi_meas", "phi_dot_meas", "psi_dot_meas"], 1):
        assert np.array_equal(seen[:, i], run.trace[col]), col


class Boom(Exception):
    pass


def test_a_controller_that_raises_stops_the_run_and_writes_nothing(scenes, tmp_path):
    def controller(m):
        if m.step == 700:
            raise Boom("no more")
        return 1.0, "release"

    out = tmp_path / "out"
    with pytest.raises(Boom, match="no more") as e:
        underarm.run(scenes / "pd_setpoint.toml", controller=controller, out=out)
    assert e.value.step == 700
    assert any("step 700" in n for n in e.value.__notes__)
    assert not out.exists()


def test_a_controller_answering_nonsense_is_a_type_error_at_its_step(scenes):
    with pytest.raises(TypeError, match="torque") as e:
        underarm.run(scenes / "pd_setpoint.toml", controller=lambda m: "fast")
    assert e.value.step == 0
    with pytest.raises(ValueError, match="engage"):
        underarm.run(scenes / "pd_setpoint.toml", controller=lambda m: (0.0, "hold"))


@pytest.mark.parametrize(
    "answer, what",
    [
        (1.0, "expected a tuple \\(torque, brake\\)"),
        ((1.0, None), "brake command"),
        ((True, "engage"), "torque to be a number"),
        ((1.0, "engage", 0.0, 0.0), "4 items"),
        ((1.0, "engage", None), "torque2 to be a number"),
        (("1.0", "engage"), "torque to be a number"),
    ],
)
def test_an_answer_that_is_not_torque_brake_and_torque2_is_an_error_naming_its_step(scenes, answer, what):
    def controller(m):
        return answer if m.step == 250 else (0.0, "engage")

    with pytest.raises(TypeError, match=what) as e:
        underarm.run(scenes / "pd_setpoint.toml", controller=controller)
    assert e.value.step == 250
    assert str(e.value).startswith("at step 250 the controller returned ")


def test_numpy_numbers_and_bools_for_the_brake_are_answers(scenes):
    run = underarm.run(
        scenes / "pd_setpoint.toml", controller=lambda m: (np.float32(0.5), m.step % 2 == 0)
    )
    assert set(run.trace["tau_cmd"]) == {0.5}
    assert run.trace["brake_cmd"][:2].tolist() == ["engage", "release"]


def test_a_python_lqr_balances_the_acrobot_with_its_joint2_torque(scenes):
    # The acrobot (joint 1 free, joint 2 a motor) driven from Python with the kind = "lqr"
    # run's own gains, u = -K (x - top), answered as (torque, brake, torque2).
    # tests/pendubot_acrobot.rs holds the built-in run's balance: within 1e-3 rad of the top
    # from 2.34 s.
    scene = underarm.Scene.load(scenes / "acrobot" / "balance.toml")
    builtin = underarm.run(scene)
    (k,) = builtin.summary["gains"]
    top = np.array([np.pi, 0.0, 0.0, 0.0])

    def lqr(m):
        e = np.array([m.phi, m.psi, m.phi_dot, m.psi_dot]) - top
        return 1.0, "release", -float(np.dot(k, e))

    trace = underarm.run(scene, controller=lqr).trace
    # Joint 1 has no motor: its answer, 1.0, is not applied; joint 2's is, within the limit.
    assert set(trace["tau1"].tolist()) == {0.0}
    assert np.abs(trace["tau2"]).max() <= scene.torque_limit
    assert np.abs(trace["tau2"]).max() > 1.0
    last = len(trace["t"]) - 1
    assert abs(trace["phi"][last] - np.pi) < 1e-3 and abs(trace["psi"][last]) < 1e-3
    # While the encoders read what they read in the built-in run the torques are its own, to
    # the rounding of K's product (nalgebra sums in another order); the rounding moves the arm
    # by 1e-12 rad within a second, which flips a count (3.1e-5 rad) late in the run (measured:
    # at step 2251 of 3000). From there the runs differ by a few counts.
    same = np.ones(len(trace["t"]), dtype=bool)
    for c in ["phi_meas", "psi_meas"]:
        same &= np.cumprod(trace[c] == builtin.trace[c]).astype(bool)
    assert same.sum() > 1000
    assert np.abs(trace["tau2"] - builtin.trace["tau2"])[same].max() < 1e-12
    for c in ["phi", "psi"]:
        assert np.abs(trace[c] - builtin.trace[c]).max() < 1e-3, c
