"""`underarm.sweep`: the rows of `underarm sweep`'s summary.csv, locally and as Ray tasks."""

import csv
import io
import pathlib
import subprocess

import pytest

import underarm

ROOT = pathlib.Path(__file__).resolve().parents[2]


def corner_of_the_grid(scenes):
    """A 2 x 2 corner of scenes/arai/grid.toml (four PTP moves), short enough for a test."""
    text = (scenes / "arai" / "grid.toml").read_text()
    grid = next(line for line in text.splitlines() if line.startswith("grid = "))
    small = 'grid = { "controller.target.phi" = [0, "pi/2"], "controller.target.psi" = ["pi/12", "pi/2"] }'
    return text.replace(grid, small)


def cli_summary(tmp_path, text):
    """`underarm sweep`'s summary.csv for the scene `text`."""
    path = tmp_path / "grid.toml"
    path.write_text(text)
    binary = ROOT / "target" / "release" / "underarm"
    assert binary.exists(), "build the command line first: cargo build --release"
    subprocess.run([binary, "sweep", path, "--out", tmp_path / "cli"], check=True, capture_output=True)
    return (tmp_path / "cli" / "summary.csv").read_text()


def rows(text):
    return list(csv.reader(io.StringIO(text)))


def as_table(result):
    return [[str(row[c]) for c in result.columns] for row in result.table]


@pytest.fixture
def grid(scenes, tmp_path):
    text = corner_of_the_grid(scenes)
    return underarm.Scene.from_toml(text, base_dir=scenes / "arai"), cli_summary(tmp_path, text)


def test_a_local_sweep_gives_the_clis_summary_csv(grid):
    scene, expected = grid
    result = underarm.sweep(scene, backend="local")
    assert result.to_csv() == expected
    assert len(result.table) == 4
    assert result.columns == rows(expected)[0]
    assert result.table[0]["controller.target.phi"] == 0.0


def test_a_ray_sweep_gives_the_clis_summary_csv_row_for_row(grid):
    ray = pytest.importorskip("ray")
    scene, expected = grid
    ray.init(num_cpus=2, _node_ip_address="127.0.0.1", include_dashboard=False,
             log_to_driver=False)
    try:
        result = underarm.sweep(scene, backend="ray", runs_per_task=1)
    finally:
        ray.shutdown()
    assert result.to_csv() == expected
    local = underarm.sweep(scene, backend="local")
    assert result.table == local.table
