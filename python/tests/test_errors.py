"""A refused plan from Python: `PlanRefused` located like a `SceneError`, its `reason` typed."""

import pickle

import pytest

import underarm


def refusal(scene):
    with pytest.raises(underarm.PlanRefused) as e:
        underarm.run(scene)
    return e.value


def test_a_refused_plan_says_where_and_why_with_a_code(scenes):
    text = (scenes / "arai" / "ptp.toml").read_text()
    text = text.replace("torque_limit = 25.0", "torque_limit = 5.0")
    e = refusal(underarm.Scene.from_toml(text))
    assert (e.file, e.key) == ("<toml>", "actuator.torque_limit")
    assert isinstance(e.line, int)
    r = e.reason
    assert r.code == "torque_limit"
    assert r.key == "actuator.torque_limit"
    assert "over the actuator's limit of 5.000 N m" in r.message
    # the reason is still the text a SceneError's reason is, and the chain ends at the plan's error
    assert r == f"plan refused: {r.message}"
    assert str(e) == f"<toml>:{e.line}: `actuator.torque_limit`: {r}"
    assert r.causes == (r.message,)
    assert isinstance(e, underarm.SceneError)


def test_hongs_refusals_have_their_codes(scenes):
    text = (scenes / "hong" / "pattern1.toml").read_text()
    e = refusal(underarm.Scene.from_toml(text.replace("psi = 0.5", "psi = 0.01")))
    assert (e.reason.code, e.key) == ("near_saddle", "initial.psi")
    assert "saddle" in e.reason.message


def test_a_reason_survives_pickling(scenes):
    text = (scenes / "hong" / "pattern1.toml").read_text()
    r = refusal(underarm.Scene.from_toml(text.replace("psi = 0.5", "psi = 0.01"))).reason
    back = pickle.loads(pickle.dumps(r))
    assert (back, back.code, back.key, back.message, back.causes) == (
        r, r.code, r.key, r.message, r.causes)
    assert type(back) is underarm.RefusalReason
