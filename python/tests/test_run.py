"""`underarm.run`: the trace and the summary as the command line writes them."""

import csv
import json

import numpy as np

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
