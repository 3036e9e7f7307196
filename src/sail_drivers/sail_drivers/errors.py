"""Exception hierarchy of sail_drivers.

Every error has a short machine-readable ``kind`` (used as a counter key by the
stream splitter and the nodes) and a message that names the field, the value and
what is allowed.

::

    SailbotError
     └── SailDriversError
          ├── NmeaError (ValueError)          kind
          │    ├── FramingError               garbage, truncated, overlong, bad_char, framing
          │    ├── ChecksumError              checksum, missing_checksum
          │    ├── FieldError                 field, field_count
          │    └── UnsupportedSentence        unsupported, proprietary, encapsulated
          ├── ConversionError (ValueError)    a sentence cannot become a reading (wrong reference, invalid)
          └── Hmc6343Error (ValueError)
               ├── UnsupportedCommandError    a command byte we do not answer
               └── ResponseError              a response of the wrong length or out of range
"""

from __future__ import annotations

from sail_msgs_py.errors import SailbotError

_SHOW_MAX = 96
"""Longest excerpt of an offending line quoted in a message (characters)."""


def excerpt(text: str | bytes, limit: int = _SHOW_MAX) -> str:
    """A printable, bounded ``repr`` of an offending line for error messages and logs."""
    shown = repr(text[:limit])
    return shown + ("..." if len(text) > limit else "")


class SailDriversError(SailbotError):
    """Base class of every error raised on purpose by sail_drivers."""


class NmeaError(SailDriversError, ValueError):
    """An NMEA 0183 sentence that cannot be used.

    ``kind`` is a short counter key; ``line`` is the offending text (possibly partial).
    """

    kind: str = "nmea"

    def __init__(self, message: str, *, line: str = "", kind: str | None = None) -> None:
        super().__init__(message)
        self.line = line
        if kind is not None:
            self.kind = kind


class FramingError(NmeaError):
    """Bad delimiters, characters or length: not a well-formed NMEA 0183 frame."""

    kind = "framing"


class ChecksumError(NmeaError):
    """The ``*hh`` checksum is missing or does not match the XOR of the sentence body."""

    kind = "checksum"


class FieldError(NmeaError):
    """A field is missing, malformed, non-finite or out of range, or the field count is wrong."""

    kind = "field"


class UnsupportedSentence(NmeaError):  # noqa: N818 (the name is the project's API)
    """A well-formed sentence whose type this codec does not decode (including proprietary ``$P...``)."""

    kind = "unsupported"

    def __init__(
        self, message: str, *, line: str = "", kind: str | None = None, talker: str = "", sentence_type: str = ""
    ) -> None:
        super().__init__(message, line=line, kind=kind)
        self.talker = talker
        self.sentence_type = sentence_type


class ConversionError(SailDriversError, ValueError):
    """A decoded sentence cannot be turned into a reading (e.g. MWV true wind where apparent is needed)."""


class Hmc6343Error(SailDriversError, ValueError):
    """Base class of HMC6343 compass protocol errors."""


class UnsupportedCommandError(Hmc6343Error):
    """A command byte that is unknown, or known but deliberately not answered by this emulation."""

    def __init__(self, message: str, *, command: int) -> None:
        super().__init__(message)
        self.command = command


class ResponseError(Hmc6343Error):
    """A response of the wrong length, or a value outside the documented range."""
