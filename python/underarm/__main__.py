"""`python -m underarm VERB SCENE [flags]`: the command line, every verb and flag of `underarm`
(`run`, `check`, `sweep`, `merge`, `robustness`, `render`, `view`, `bench`), writing the same
files, with the controller kinds of this package's module: the built-in ones and
`kind = "python"` (a controller written in Python, `callable = "module:attribute"`)."""

import signal
import sys

from . import _underarm


def main(argv=None):
    """Runs the command line `argv` (default: this process's arguments) and returns its exit
    status, as the `underarm` binary's."""
    argv = sys.argv[1:] if argv is None else list(argv)
    # Ctrl-C stops the command as it stops the binary (Rust code does not look at Python's
    # signal flags while it runs).
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    sys.stdout.flush()
    return _underarm.cli(["underarm", *argv])


if __name__ == "__main__":
    sys.exit(main())
