"""The package's exceptions. Errors raised by a user's controller are not wrapped: they come
back as themselves, with a `step` attribute and a note saying where the run stopped."""


class UnderarmError(Exception):
    """Base of the errors underarm raises."""


class SceneError(UnderarmError, ValueError):
    """A scene that does not parse or check. `file`, `line` and `key` say where (each may be
    None), `reason` what was expected; the message reads like the command line's."""

    def __init__(self, message, file=None, line=None, key=None, reason=None):
        super().__init__(message)
        self.file = file
        self.line = line
        self.key = key
        self.reason = reason


class RefusalReason(str):
    """Why a plan was refused, typed. It is the text a `SceneError`'s `reason` is ("plan
    refused: ...") and compares and prints as that text; beside it, `code` is a stable,
    machine-readable name of the reason (e.g. "torque_limit", "near_saddle", or a kind's own),
    `key` the scene key the plan founders on (or None), `message` the reason's own sentence and
    `causes` the messages of the Rust error's `source()` chain, the reason's first."""

    def __new__(cls, text, code, key=None, message=None, causes=()):
        self = super().__new__(cls, text)
        self.code = code
        self.key = key
        self.message = message
        self.causes = tuple(causes)
        return self

    def __reduce__(self):
        return (type(self), (str(self), self.code, self.key, self.message, self.causes))

    def __repr__(self):
        return f"RefusalReason(code={self.code!r}, key={self.key!r}, message={self.message!r})"


class PlanRefused(SceneError):
    """A controller refused the plan its scene asks for (before any step), located at the key
    the plan is wrong in. Its `reason` is a `RefusalReason`: the text, with the refusal's `code`,
    `key`, `message` and `causes`."""


class Diverged(UnderarmError):
    """The run diverged: a NaN or infinite torque or reading, or the plant ran away (a joint
    rate over 1e4 rad/s). From `underarm.run`: `run` is the partial `Run` (its trace up to the
    divergence), `t` when it diverged (s) and `code` what diverged (`runaway`, `bad_reading`,
    `bad_torque`); from a stepped `Sim` these are None."""

    run = None
    t = None
    code = None


class OutputError(UnderarmError):
    """A run's or a sweep's files could not be written."""
