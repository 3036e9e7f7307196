"""Exception hierarchy of sail_bringup."""

from sail_msgs_py.errors import SailbotError


class BringupError(SailbotError):
    """Base class of every error raised by sail_bringup."""


class UsageError(BringupError):
    """A command-line argument has a value that is not allowed."""
