"""`underarm.sweep`: the rows of `underarm sweep`'s summary.csv, locally and as Ray tasks."""

import csv
import io
from math import pi
import pathlib
import subprocess

import pytest

import underarm

ROOT = pathlib.Path(__file__).resolve().parents[2]


def corner_of_the_grid(scenes):
    """A corner of scenes/arai/grid.toml, short enough for a test: four PTP moves, and two
    targets at psi = 2.25 rad, near the singular configuration, whose plans are refused."""
    text = (scenes / "arai" / "grid.toml").read_text()
    grid = next(line for line in text.splitlines() if line.startswith("grid = "))
    small = ('grid = { "controller.target.phi" = [0, "pi/2"], '
             '"controller.target.psi" = ["pi/12", "pi/2", 2.25] }')
    return text.replace(grid, small)


def cli_summary(path):
    """`underarm sweep`'s summary.csv for the scene file at `path`."""
    tmp_path = path.parent
    binary = ROOT / "target" / "release" / "underarm"
    assert binary.exists(), "build the command line first: cargo build --release"
    subprocess.run([binary, "sweep", path, "--out", tmp_path / "cli"], check=True, capture_output=True)
    return (tmp_path / "cli" / "summary.csv").read_text()


def rows(text):
    return list(csv.reader(io.StringIO(text)))


@pytest.fixture
def grid(scenes, tmp_path):
    # A file, so that the refusals' reasons name the same file both ways.
    path = tmp_path / "grid.toml"
    path.write_text(corner_of_the_grid(scenes))
    return underarm.Scene.load(path), cli_summary(path)


def test_a_local_sweep_gives_the_clis_summary_csv(grid):
    scene, expected = grid
    result = underarm.sweep(scene, backend="local")
    assert result.to_csv() == expected
    assert result.columns == rows(expected)[0]
    assert [r["status"] for r in result.table] == ["ok", "ok", "refused"] * 2
    assert [r["run"] for r in result.table] == list(range(6))
    assert [r["controller.target.psi"] for r in result.table[:3]] == [pi / 12, pi / 2, 2.25]
    # the refusals' codes are a column beside their reasons
    assert result.columns[:5] == ["run", "seed", "status", "reason", "reason_code"]
    for row, line in zip(result.table, rows(expected)[1:], strict=True):
        assert [str(row[c]) for c in result.columns[:5]] == line[:5]
        for c, cell in zip(result.columns[5:], line[5:], strict=True):
            assert (row[c] is None) == (cell == ""), c
            if cell:
                assert row[c] == float(cell), c
    refused = result.table[2]
    assert "below the controllability margin" in refused["reason"]
    assert refused["reason_code"] == "near_uncontrollable"
    assert result.table[0]["reason_code"] == ""
    assert refused["peak_torque"] is None
    ok_peaks = [r["peak_torque"] for r in result.table if r["status"] == "ok"]
    assert result.aggregates["peak_torque"]["max"] == max(ok_peaks)


def test_a_ray_tasks_shares_give_the_clis_rows_each_run_in_lockstep_as_alone(grid):
    # What each Ray task runs (`sweep_rows` of its range, the Rapier runs of a range in
    # lockstep on one world), here without Ray: shares of 4 and 2 runs, then 1 each.
    scene, expected = grid
    n = underarm._underarm.sweep_len(scene)
    for cuts in ([0, 4, n], list(range(n + 1))):
        rows = []
        for start, end in zip(cuts, cuts[1:]):
            rows += underarm._underarm.sweep_rows(scene, start, end)
        assert underarm._underarm.sweep_collect(scene, rows).to_csv() == expected, cuts


def test_a_ray_sweep_gives_the_clis_summary_csv_row_for_row(grid):
    ray = pytest.importorskip("ray")
    scene, expected = grid
    ray.init(num_cpus=2, _node_ip_address="127.0.0.1", include_dashboard=False,
             log_to_driver=False)
    try:
        result = underarm.sweep(scene, backend="ray", runs_per_task=4)
    finally:
        ray.shutdown()
    assert result.to_csv() == expected
    local = underarm.sweep(scene, backend="local")
    assert result.table == local.table


def test_a_scene_without_a_sweep_or_with_a_bad_point_is_a_scene_error(scenes):
    text = (scenes / "arai" / "grid.toml").read_text()
    with pytest.raises(underarm.SceneError, match=r"^<toml>: `sweep`: no \[sweep\] table") as e:
        underarm.sweep(underarm.Scene.from_toml(text.split("[sweep]")[0]))
    assert e.value.key == "sweep"
    bad = text.replace('"controller.target.phi" = { from = 0, to = "pi/2", step = "pi/12" }',
                       '"arm.link2.mass" = [-1]')
    with pytest.raises(underarm.SceneError) as e:
        underarm.sweep(underarm.Scene.from_toml(bad))
    assert e.value.key == "arm.link2.mass"
    assert str(e.value).count("<toml>") == 1, str(e.value)
    assert "expected a positive number, got -1 (at sweep point [arm.link2.mass = -1" in str(e.value)


def test_a_pd_sweeps_rows_say_how_each_run_ended(scenes):
    # pd_setpoint.toml: joint 1 by PD to 1 rad, joint 2 held by the brake at pi/6.
    sweep = '\n[sweep]\ngrid = { "controller.kp" = [40.0, 80.0] }\n'
    text = (scenes / "pd_setpoint.toml").read_text() + sweep
    result = underarm.sweep(underarm.Scene.from_toml(text))
    state = [f"final_state.{k}" for k in ("phi", "psi", "phi_dot", "psi_dot")]
    assert result.columns[result.columns.index("diverged") + 1 :] == [*state, "aim_error.phi"]
    for row, kp in zip(result.table, [40.0, 80.0], strict=True):
        assert row["aim_error.phi"] == row["final_state.phi"] - 1.0
        assert abs(row["final_state.psi"] - pi / 6) < 1e-6, "the brake held joint 2"
        scene = underarm.Scene.from_toml(text)
        scene.set("controller.kp", kp)
        end = underarm.run(scene).summary["final_state"]
        assert [row[c] for c in state] == [end["phi"], end["psi"], end["phi_dot"], end["psi_dot"]]


def test_a_sweeps_plots_written_from_python_are_the_clis_sized_for_a_column(scenes, tmp_path):
    path = tmp_path / "column.toml"
    path.write_text(corner_of_the_grid(scenes) + '\n[output]\nfigure_width = "3.4in"\n')
    cli_summary(path)
    underarm.sweep(underarm.Scene.load(path), backend="local").write(tmp_path / "py")
    svgs = sorted(p.name for p in (tmp_path / "cli").glob("*.svg"))
    assert "error_map_psi.svg" in svgs
    for name in svgs:
        cli, py = (tmp_path / d / name for d in ("cli", "py"))
        assert py.read_bytes() == cli.read_bytes(), name
    # drawn 3.4 in wide, as `[output] figure_width` asks
    assert '<svg width="3.400in"' in (tmp_path / "py" / "error_map_psi.svg").read_text()[:100]
