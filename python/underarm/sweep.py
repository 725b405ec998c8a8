"""`underarm.sweep`: a scene's `[sweep]` (a grid of values, or seeded repetitions) run on this
machine's cores or as Ray tasks on a cluster, giving the rows of `underarm sweep`'s
`summary.csv` either way."""

import os

from . import _underarm

__all__ = ["Sweep", "sweep"]


class Sweep:
    """A sweep's results. `table` is `summary.csv`: one dict per run, keys in its column order
    (`run`, `seed`, `status`, `reason`, `reason_code` where a run was refused or diverged, the
    grid keys, the draws, the runs' numbers; None where a run lacks a number, as a refused run
    does). `aggregates` is `summary.json`'s, over the `ok` runs."""

    def __init__(self, result):
        self._result = result
        self.columns = [*result.lead_columns, *result.columns]
        self.table = result.table()

    @property
    def aggregates(self):
        return self._result.aggregates()

    def to_csv(self):
        """`summary.csv`'s text, byte for byte."""
        return self._result.to_csv()

    def write(self, dir):
        """Writes `summary.csv`, `summary.json` and the sweep's plots into `dir`, as `underarm
        sweep --out` does."""
        self._result.write(os.fspath(dir))

    def __len__(self):
        return len(self.table)

    def __repr__(self):
        return f"Sweep({self._result.scene!r}, runs={len(self.table)})"


def _chunks(n, parts):
    """`range(n)` cut into at most `parts` contiguous, nearly equal pieces."""
    parts = max(1, min(parts, n))
    size, extra = divmod(n, parts)
    start = 0
    for i in range(parts):
        end = start + size + (i < extra)
        yield start, end
        start = end


def sweep(scene, backend="local", address=None, threads=None, runs_per_task=None):
    """Runs `scene`'s `[sweep]` and returns a `Sweep`.

    `backend="local"`: every run on this machine, `threads` worker threads (default: all
    cores). `backend="ray"`: the runs as Ray tasks (`pip install ./python[ray]`), on the Ray
    cluster at `address` (`None`: start or join a local one; `"auto"`: the cluster this machine
    belongs to), `runs_per_task` runs each (default: about four tasks per CPU). The rows are
    the same either way, in the same order.
    """
    from . import _scene

    scene = _scene(scene)
    if backend == "local":
        return Sweep(_underarm.sweep_local(scene, threads))
    if backend == "ray":
        return Sweep(_ray(scene, address, runs_per_task))
    raise ValueError(f'expected backend "local" or "ray", got {backend!r}')


def _ray(scene, address, runs_per_task):
    import ray

    if not ray.is_initialized():
        ray.init(address=address)
    n = _underarm.sweep_len(scene)
    if runs_per_task is None:
        cpus = int(ray.cluster_resources().get("CPU", 1))
        parts = 4 * cpus
    else:
        parts = -(-n // max(1, int(runs_per_task)))
    task = ray.remote(_run_range)
    ref = ray.put(scene)
    futures = [task.remote(ref, start, end) for start, end in _chunks(n, parts)]
    rows = [row for chunk in ray.get(futures) for row in chunk]
    return _underarm.sweep_collect(scene, rows)


def _run_range(scene, start, end):
    """Runs `start..end` of the sweep's runs, one after another, on this Ray worker."""
    return _underarm.sweep_rows(scene, start, end)
