"""Steps per second of a Gymnasium vector env of 64 arms, against Gymnasium's own MuJoCo env of
the same size, measured in one run on this machine.

`underarm/Arm-v0` vectorized (`vectorization_mode="vector_entry_point"`: `underarm.VecSim`,
the arms in lockstep on shared Rapier worlds, one per thread) on a swinging arm (Table I's links
under gravity, 1 ms a step), against `InvertedDoublePendulum-v5` (MuJoCo, a cart and two
hinges, 5 steps of 10 ms an env step) vectorized by Gymnasium (`sync`: one process; with
`--async` also `async`, a process an env), each given seeded uniform random actions, autoresetting as its
episodes end. The ratio is underarm's steps per second over MuJoCo's fastest mode's (aim: 2).

    scripts/mujoco-venv                                   # target/mujoco-venv, with MuJoCo
    target/mujoco-venv/bin/pip install "./python[gym]" "gymnasium[mujoco]"
    target/mujoco-venv/bin/python python/bench/vec_env.py [--steps 1000] [--repeats 3]

Each timing is the best of `--repeats`, alternated so that every side sees the same load.
"""

import argparse
import time

import gymnasium
import numpy as np

import underarm
import underarm.gym  # noqa: F401 (registers the environments)

N = 64

SCENE = """
name = "bench-vec-swing"
duration = 5.0
[initial]
phi = "-pi/4"
[plant]
gravity = 9.81
[controller]
kind = "pd"
setpoint = 0
kp = 0
kd = 0
"""


def rate(make, steps, seed):
    """Env steps per second of `steps` vector steps of seeded random actions (the reset not
    timed)."""
    env = make()
    env.reset(seed=seed)
    env.action_space.seed(seed)
    actions = [env.action_space.sample() for _ in range(steps)]
    start = time.perf_counter()
    for a in actions:
        env.step(a)
    elapsed = time.perf_counter() - start
    env.close()
    return N * steps / elapsed


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--steps", type=int, default=1000, help="vector steps a timing (default: 1000)")
    p.add_argument("--repeats", type=int, default=3, help="timings a side (default: 3)")
    p.add_argument("--async", dest="include_async", action="store_true",
                   help="also Gymnasium's async mode (a process an env: slow on few cores)")
    args = p.parse_args()
    scene = underarm.Scene.from_toml(SCENE)
    sides = {
        "underarm Arm-v0 (VecSim)": lambda: gymnasium.make_vec(
            "underarm/Arm-v0", num_envs=N, vectorization_mode="vector_entry_point", scene=scene
        ),
        "MuJoCo InvertedDoublePendulum-v5 sync": lambda: gymnasium.make_vec(
            "InvertedDoublePendulum-v5", num_envs=N, vectorization_mode="sync"
        ),
    }
    if args.include_async:
        sides["MuJoCo InvertedDoublePendulum-v5 async"] = lambda: gymnasium.make_vec(
            "InvertedDoublePendulum-v5", num_envs=N, vectorization_mode="async"
        )
    best = {name: 0.0 for name in sides}
    for r in range(args.repeats):
        for name, make in sides.items():
            best[name] = max(best[name], rate(make, args.steps, seed=r))
    import mujoco

    print(f"{N} envs, {args.steps} vector steps of seeded random actions, best of {args.repeats}"
          f" (gymnasium {gymnasium.__version__}, MuJoCo {mujoco.__version__}):")
    for name, steps_per_s in best.items():
        print(f"  {name:<40} {steps_per_s:10.0f} env steps/s")
    ours = best["underarm Arm-v0 (VecSim)"]
    theirs = max(v for k, v in best.items() if k.startswith("MuJoCo"))
    print(f"  ratio (underarm over MuJoCo's fastest mode) {ours / theirs:.2f}")


if __name__ == "__main__":
    main()
