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


class PlanRefused(SceneError):
    """A controller refused the plan its scene asks for (before any step), located at the key
    the plan is wrong in."""


class Diverged(UnderarmError):
    """The plant ran away (a NaN, or a joint rate over 1e4 rad/s) while a `Sim` was stepped."""


class OutputError(UnderarmError):
    """A run's or a sweep's files could not be written."""
