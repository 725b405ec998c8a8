"""`underarm.Model`: the scene's arm model from Python, checked against its own physics (finite
differences, energy, the inverse of the forward dynamics) and against Rust runs."""

import re

import numpy as np
import pytest

import underarm
from conftest import ROOT

# A fully actuated arm with every term: gravity at the screen's down (the default `down`),
# viscous and Coulomb friction on both joints, a joint-1 rotor.
BOTH = """
name = "both"
[arm.link1]
length = 0.3
mass = 1.2
com = 0.14
inertia = 0.01
[arm.link2]
length = 0.25
mass = 0.7
com = 0.1
inertia = 0.004
[arm.joint1]
viscous = 0.05
coulomb = 0.1
rotor_inertia = 0.002
[arm.joint2]
mode = "motor"
viscous = 0.02
coulomb = 0.05
[plant]
gravity = 9.81
"""


def model(text):
    """The model of a scene's text (its timing added)."""
    return underarm.Model(underarm.Scene.from_toml("duration = 1.0\ncontrol_period = 0.001\n" + text))


@pytest.fixture
def pendubot(scenes):
    return underarm.Model(underarm.Scene.load(scenes / "pendubot" / "balance.toml"))


def states(n, seed=0, rate=3.0):
    """`n` states: angles over a turn either way, rates within `rate` rad/s."""
    rng = np.random.default_rng(seed)
    return np.hstack([rng.uniform(-np.pi, np.pi, (n, 2)), rng.uniform(-rate, rate, (n, 2))])


def rk4(f, x, h):
    k1 = f(x)
    k2 = f(x + h / 2 * k1)
    k3 = f(x + h / 2 * k2)
    k4 = f(x + h * k3)
    return x + h * (k1 + 2 * k2 + 2 * k3 + k4) / 6


def derivative(m, u):
    """`x' = [q', q'']` of states `(N, 4)` with the motors' torques `u` held."""
    return lambda x: np.hstack([x[:, 2:], m.forward_dynamics(x, u)])


def test_the_docs_line_linearizes_the_pendubot_at_the_top(pendubot):
    x, u = np.array([np.pi, 0.0, 0.0, 0.0]), np.zeros(1)
    A, B = pendubot.linearize(x, u)
    assert A.shape == (4, 4) and B.shape == (4, 1)
    assert pendubot.motors == 1 and pendubot.driven == [1]
    # Frictionless, upright: the spectrum is symmetric about the imaginary axis and a real
    # pair is unstable; hanging (down = 0: the angles' zero) it is a pair of oscillations.
    eig = np.sort_complex(np.linalg.eigvals(A))
    assert np.allclose(eig, -eig[::-1], atol=1e-9)
    assert eig[-1].real > 1.0 and abs(eig[-1].imag) == 0.0
    hanging = np.linalg.eigvals(pendubot.linearize(np.zeros(4), u)[0])
    assert np.abs(hanging.real).max() < 1e-9 and np.abs(hanging.imag).min() > 1.0
    # B is M^-1's first column: joint 1's torque.
    minv = np.linalg.inv(pendubot.mass_matrix(x[:2]))
    assert np.allclose(B[2:, 0], minv[:, 0], rtol=1e-12)


def test_the_docs_example_runs_as_written(monkeypatch):
    # docs/python.md, "The model": its first code block, run from the repository's root.
    page = (ROOT / "docs" / "python.md").read_text()
    section = page[page.index("## The model") :]
    code = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    monkeypatch.chdir(ROOT)
    names = {}
    exec(code, names)
    assert names["A"].shape == (4, 4) and names["B"].shape == (4, 1)


def test_every_method_takes_one_state_or_many():
    m, n = model(BOTH), 5
    x, u = states(n), np.ones((n, 2))
    q, qdot = x[:, :2], x[:, 2:]
    single = {
        "mass_matrix": (m.mass_matrix(q[0]), (2, 2)),
        "coriolis": (m.coriolis(q[0], qdot[0]), (2,)),
        "gravity": (m.gravity(q[0]), (2,)),
        "friction": (m.friction(qdot[0]), (2,)),
        "forward_dynamics": (m.forward_dynamics(x[0], u[0]), (2,)),
        "inverse_dynamics": (m.inverse_dynamics(q[0], qdot[0], qdot[0]), (2,)),
        "energy": (np.asarray(m.energy(x[0])), ()),
        "A": (m.linearize(x[0], u[0])[0], (4, 4)),
        "B": (m.linearize(x[0], u[0])[1], (4, 2)),
    }
    batched = {
        "mass_matrix": m.mass_matrix(q),
        "coriolis": m.coriolis(q, qdot),
        "gravity": m.gravity(q),
        "friction": m.friction(qdot),
        "forward_dynamics": m.forward_dynamics(x, u),
        "inverse_dynamics": m.inverse_dynamics(q, qdot, qdot),
        "energy": m.energy(x),
        "A": m.linearize(x, u)[0],
        "B": m.linearize(x, u)[1],
    }
    assert isinstance(m.energy(x[0]), float)
    for name, (one, shape) in single.items():
        assert one.shape == shape, name
        assert batched[name].shape == (n, *shape), name
        # Row 0 of a batch is the single state's answer, to the last bit.
        assert batched[name][0].tobytes() == one.tobytes(), name
    # One state (or one input) goes with every row of the other; lists and ints are arrays.
    assert np.array_equal(m.forward_dynamics(x, [1, 1]), batched["forward_dynamics"])
    assert np.array_equal(m.forward_dynamics(x[0].tolist(), u)[0], single["forward_dynamics"][0])


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda m: m.mass_matrix(np.zeros(3)), r"`q` of shape \(2,\) or \(N, 2\) .*got shape \(3,\)"),
        (lambda m: m.energy(np.zeros((2, 4, 1))), r"`x` of shape \(4,\) or \(N, 4\) .*\(2, 4, 1\)"),
        (lambda m: m.energy(1.0), r"`x` of shape \(4,\) or \(N, 4\) .*got shape \(\)"),
        (lambda m: m.linearize(np.zeros(4), np.zeros(2)), r"`u` of shape \(1,\) or \(N, 1\)"),
        (lambda m: m.forward_dynamics(np.zeros((3, 4)), np.zeros((2, 1))), r"`x` and `u` .*3 and 2"),
        (lambda m: m.coriolis(np.zeros(2), np.zeros((2, 3))), r"`qdot` of shape \(2,\)"),
        (lambda m: m.inverse_dynamics(np.zeros(2), np.zeros(2), [0.0]), r"`qddot` of shape"),
    ],
)
def test_a_wrong_shape_is_a_value_error_naming_the_shape_expected(pendubot, call, message):
    with pytest.raises(ValueError, match=message):
        call(pendubot)


def test_the_scenes_defaults_are_the_models(scenes):
    # No [arm], no [plant]: the Arai & Tachi Table I arm, horizontal, joint 1 driven.
    m = model('name = "defaults"\n')
    assert m.driven == [1]
    for psi in [0.0, 0.4, 2.0, -2.5]:
        M = m.mass_matrix([0.3, psi])
        c = np.cos(psi)
        assert np.allclose(M, [[0.61 + 0.090 * c, 0.030 + 0.045 * c], [0.030 + 0.045 * c, 0.030]])
    assert np.array_equal(m.gravity(states(4)[:, :2]), np.zeros((4, 2)))
    # default.toml's Table I friction: viscous 2.2, Coulomb 4.3 on joint 1, sgn(0) = 0.
    f = underarm.Model(underarm.Scene.load(scenes / "default.toml")).friction(
        [[1.0, 5.0], [-0.5, 0.0], [0.0, -1.0]]
    )
    assert np.allclose(f, [[2.2 + 4.3, 0.0], [-1.1 - 4.3, 0.0], [0.0, 0.0]])
    # Gravity pulls toward `down`: the hanging arm, at rest there, needs no torque.
    screen = model(BOTH)  # down = -pi/2 (the default)
    assert np.abs(screen.gravity([-np.pi / 2, 0.0])).max() < 1e-15
    assert screen.gravity([0.0, 0.0])[0] > 0.0  # horizontal, it must hold the arm up
    assert model('name = "acro"\n[arm.joint1]\nmode = "free"\n[arm.joint2]\nmode = "motor"\n').driven == [2]


def test_an_arm_the_model_does_not_describe_is_refused(scenes):
    with pytest.raises(ValueError, match=r"arm\.gear"):
        underarm.Model(underarm.Scene.load(scenes / "arai" / "step_law5.toml"))
    with pytest.raises(ValueError, match=r"arm\.joint2\.rotor_inertia"):
        model('name = "r"\n[arm.joint2]\nmode = "motor"\nrotor_inertia = 0.001\n')


def test_the_terms_are_the_lagrangians():
    m, h = model(BOTH), 1e-6
    x = states(20, seed=1)
    q, qdot = x[:, :2], x[:, 2:]
    M = m.mass_matrix(q)
    assert np.allclose(M, np.swapaxes(M, 1, 2)) and (np.linalg.eigvalsh(M) > 0).all()
    # Gravity is dV/dq, V the energy at rest (central differences: h^2 V''' ~ 1e-11).
    rest = np.hstack([q, np.zeros_like(q)])
    for j in range(2):
        e = np.zeros(4)
        e[j] = h
        dv = (m.energy(rest + e) - m.energy(rest - e)) / (2 * h)
        assert np.allclose(m.gravity(q)[:, j], dv, rtol=1e-7, atol=1e-8)
    # The Coriolis torques do no work beyond the mass matrix's change: q'^T C q' =
    # q'^T (dM/dt) q' / 2 (the skew symmetry of dM/dt - 2C), dM/dt = dM/dpsi psi'.
    dm = (m.mass_matrix(q + [0, h]) - m.mass_matrix(q - [0, h])) / (2 * h)
    power = np.einsum("ni,ni->n", qdot, m.coriolis(q, qdot))
    half = 0.5 * np.einsum("ni,nij,nj->n", qdot, dm * qdot[:, 1:2, None], qdot)
    assert np.allclose(power, half, rtol=1e-7, atol=1e-7)


def test_inverse_dynamics_inverts_forward_dynamics():
    for text, motors in [(BOTH, 2), ('name = "p"\n[plant]\ngravity = 9.81\n', 1)]:
        m = model(text)
        x = states(50, seed=2)
        u = np.random.default_rng(3).uniform(-2, 2, (50, motors))
        tau = m.inverse_dynamics(x[:, :2], x[:, 2:], m.forward_dynamics(x, u))
        joints = np.zeros((50, 2))
        joints[:, np.array(m.driven) - 1] = u
        # What the motors gave, and nothing at an undriven joint, to rounding.
        assert np.abs(tau - joints).max() < 1e-12 * (1 + np.abs(m.gravity(x[:, :2])).max())


def test_the_linearization_is_the_finite_differences_of_the_dynamics():
    # Central differences err by h^2 f''' / 6 (about 1e-9 at h = 1e-6) and by rounding,
    # eps |f| / h (about 1e-8): the analytic derivatives agree to 1e-6 relative. Rates stay
    # clear of 0, where the Coulomb term jumps (its derivative taken as 0 is exact elsewhere).
    for text, motors in [(BOTH, 2), ("name = 'a'\n[arm.joint1]\nmode = 'free'\n[arm.joint2]\n"
                                     "mode = 'motor'\n[plant]\ngravity = 9.81\ndown = 0.3\n", 1)]:
        m, h = model(text), 1e-6
        x = states(10, seed=4)
        x[:, 2:] = np.where(np.abs(x[:, 2:]) < 0.1, 0.5, x[:, 2:])
        u = np.random.default_rng(5).uniform(-1, 1, (10, motors))
        A, B = m.linearize(x, u)
        f = lambda x, u: np.hstack([x[:, 2:], m.forward_dynamics(x, u)])
        for j in range(4):
            e = np.zeros(4)
            e[j] = h
            fd = (f(x + e, u) - f(x - e, u)) / (2 * h)
            assert np.allclose(A[:, :, j], fd, rtol=1e-6, atol=1e-6), j
        for k in range(motors):
            e = np.zeros(motors)
            e[k] = h
            fd = (f(x, u + e) - f(x, u - e)) / (2 * h)
            assert np.allclose(B[:, :, k], fd, rtol=1e-6, atol=1e-6), k


def test_a_frictionless_swing_keeps_its_energy(pendubot):
    # 16 pendubot swings of 1 s from rest, up to a half turn out, integrated here by RK4 on the
    # model's forward dynamics: RK4's energy error goes as h^4, so halving the step divides the
    # drift by about 16. Measured: 1.4e-9 J at h = 1 ms and 6.8e-11 J at 0.5 ms (a ratio of
    # 20), the swings' energies between -3.4 and 3.4 J.
    x0 = states(16, seed=6, rate=0.0)
    drift = []
    for h in [1e-3, 5e-4]:
        f, x = derivative(pendubot, np.zeros(1)), x0
        for _ in range(round(1.0 / h)):
            x = rk4(f, x, h)
        drift.append(np.abs(pendubot.energy(x) - pendubot.energy(x0)).max())
    assert drift[0] < 1e-8, drift
    assert 8 < drift[0] / drift[1] < 32, drift


def test_a_swing_integrated_here_is_the_analytic_plants(scenes, pendubot):
    # The analytic plant steps RK4 at control_period / substeps on the same model: without
    # friction (no stick-slip events) the two differ by rounding only, grown over 1 s of a
    # chaotic swing (measured: 5e-15 rad).
    scene = underarm.Scene.load(scenes / "pendubot" / "balance.toml")
    scene.set("plant.engine", "analytic")
    scene.set("duration", 1.0)
    sim = underarm.Sim(scene)
    x = np.array([[2.0, -1.0, 0.0, 0.0]])
    sim.reset(state=tuple(x[0]))
    h = scene.control_period / scene.get("plant.substeps")
    f = derivative(pendubot, np.zeros(1))
    worst = 0.0
    while not sim.done:
        sim.step(0.0, "release")
        for _ in range(scene.get("plant.substeps")):
            x = rk4(f, x, h)
        worst = max(worst, np.abs(np.array(sim.state) - x[0]).max())
    assert np.ptp(sim.trace()["phi"]) > 1.0, "it swung"
    assert worst < 1e-12, worst


def care(A, B, Q, R):
    """The continuous Riccati equation's stabilizing solution: the Hamiltonian's stable
    invariant subspace."""
    G = B @ np.linalg.solve(R, B.T)
    H = np.block([[A, -G], [-Q, -A.T]])
    w, v = np.linalg.eig(H)
    stable = v[:, w.real < 0]
    return np.real(stable[4:] @ np.linalg.inv(stable[:4]))


def test_lqr_from_the_model_is_the_lqr_kinds_design(scenes):
    # The acrobot's kind = "lqr" designs on the same linearization: the gains and the closed
    # loop's eigenvalues a Rust run reports are those designed here from Model.linearize.
    scene = underarm.Scene.load(scenes / "acrobot" / "balance.toml")
    scene.set("duration", 0.01)
    summary = underarm.run(scene).summary
    m = underarm.Model(scene)
    A, B = m.linearize([np.pi, 0.0, 0.0, 0.0], [0.0])
    Q, R = np.diag(scene.get("controller.q")), np.diag(scene.get("controller.r"))
    K = np.linalg.solve(R, B.T @ care(A, B, Q, R))
    assert np.allclose(K, summary["gains"], rtol=1e-9)
    eig = np.sort_complex(np.linalg.eigvals(A - B @ np.array(summary["gains"])))
    reported = np.sort_complex([complex(re, im) for re, im in summary["closed_loop_eigenvalues"]])
    assert np.allclose(eig, reported, rtol=1e-9)
