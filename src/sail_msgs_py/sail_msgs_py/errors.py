"""Exception hierarchy of sail_msgs_py, and the root of every sailbot error.

Each package derives its own small hierarchy from :class:`SailbotError`, so the
``sailbot`` CLI can turn any of them into a clear message and a non-zero exit.
"""


class SailbotError(Exception):
    """Root of every error raised on purpose by a sailbot package (bad input, bad state)."""


class SailMsgsError(SailbotError):
    """Base class of every error raised by sail_msgs_py."""


class GeoError(SailMsgsError, ValueError):
    """A latitude, longitude or ENU value is outside what the conversion allows."""


class ProcessError(SailMsgsError, RuntimeError):
    """A supervised node process failed to start, died, or did not stop."""


class CdrError(SailMsgsError, ValueError):
    """Serialized message bytes too short, or in an encapsulation this code does not read."""
