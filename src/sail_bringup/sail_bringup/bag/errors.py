"""Exception hierarchy of the bag tools (record, play, info, recover, plot).

Every message names the file, topic or option, the value, and what is allowed,
so that the ``sailbot`` CLI can print it as a one-line error (exit code 2).
"""

from __future__ import annotations

from sail_bringup.errors import BringupError


class BagError(BringupError):
    """Base class of every error raised by :mod:`sail_bringup.bag`."""


class BagNotFoundError(BagError, FileNotFoundError):
    """The bag directory or file does not exist, or holds no storage file."""


class BagExistsError(BagError, FileExistsError):
    """The output directory exists already (and ``--overwrite`` was not given or cannot apply)."""


class CorruptBagError(BagError):
    """A storage file or ``metadata.yaml`` cannot be parsed."""


class UnknownTypeError(BagError):
    """A message type is not known to the typestore or to rclpy."""


class BagOptionError(BagError, ValueError):
    """An option of record/play/recover/plot has a value that is not allowed."""


class BagWriteError(BagError, OSError):
    """Writing the bag failed (disk full, permissions, closed writer)."""
