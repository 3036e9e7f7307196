"""HMC6343 tilt-compensated compass protocol: command bytes and 6-byte responses, encode and decode.

On the compass link (DESIGN section 5) the microcontroller sends one command byte
and the compass answers (for "post" commands) with 6 bytes, most significant byte
first. For ``0x50`` (post heading) they are heading as uint16 and pitch and roll as
int16, all in tenths of a degree:

- heading: clockwise from magnetic north, 0-3599 when we write it (the datasheet allows
  0-3600; 3600 is read as 0);
- pitch: positive bow (sensor x axis) up, -900..900;
- roll: positive starboard side down, -900..900.

These are the aircraft senses of the chip. :class:`Hmc6343Attitude` keeps them in
radians; :func:`imu_reading_from_hmc6343` and :func:`hmc6343_from_imu_reading` convert
to and from REP-103 readings (ENU yaw; FLU pitch is positive bow DOWN, so it is negated).

Every documented command is in :data:`COMMANDS`. :class:`Hmc6343Responder` answers
0x50, 0x55 (post tilt) and 0x65 (operational mode), accepts the mode, orientation,
calibration, reset and sleep commands (no reply, as the chip), and rejects the raw
sensor posts 0x40 and 0x45 and the EEPROM commands 0xE1 and 0xF1 with
:class:`~sail_drivers.errors.UnsupportedCommandError` (after consuming their argument bytes).
"""

from __future__ import annotations

import math
import struct
from dataclasses import dataclass
from enum import IntEnum

from sail_drivers.errors import Hmc6343Error, ResponseError, UnsupportedCommandError
from sail_msgs_py.frames import wrap_2pi, yaw_enu_to_yaw_ned, yaw_ned_to_yaw_enu
from sail_msgs_py.readings import ImuReading

TENTH_DEG_RAD = math.pi / 1800.0
"""One tenth of a degree in radians (the HMC6343 angle resolution)."""
HEADING_MAX_TENTHS = 3599
"""Largest heading we write (tenths of a degree); the datasheet's 3600 is read as 0."""
TILT_MAX_TENTHS = 900
"""Pitch and roll limits, tenths of a degree either side (datasheet: +-90 deg)."""
RESPONSE_LEN = 6
"""Bytes in a post-heading, post-tilt, post-accel or post-mag response."""
_BE3 = struct.Struct(">Hhh")
_BE3S = struct.Struct(">hhh")


class Hmc6343Command(IntEnum):
    """Command bytes of the HMC6343 (Honeywell datasheet, table "HMC6343 commands")."""

    POST_ACCEL = 0x40
    POST_MAG = 0x45
    POST_HEADING = 0x50
    POST_TILT = 0x55
    POST_OP_MODE1 = 0x65
    ENTER_USER_CALIBRATION = 0x71
    ORIENT_LEVEL = 0x72
    ORIENT_UPRIGHT_EDGE = 0x73
    ORIENT_UPRIGHT_FRONT = 0x74
    ENTER_RUN_MODE = 0x75
    ENTER_STANDBY_MODE = 0x76
    EXIT_USER_CALIBRATION = 0x7E
    RESET = 0x82
    ENTER_SLEEP_MODE = 0x83
    EXIT_SLEEP_MODE = 0x84
    READ_EEPROM = 0xE1
    WRITE_EEPROM = 0xF1


@dataclass(frozen=True, slots=True)
class CommandSpec:
    """What a command takes and returns, and whether this emulation answers it."""

    arg_len: int
    """Argument bytes that follow the command byte."""
    response_len: int
    """Bytes the chip sends back."""
    answered: bool
    """False: :class:`Hmc6343Responder` rejects it with UnsupportedCommandError."""
    meaning: str


C = Hmc6343Command
COMMANDS: dict[Hmc6343Command, CommandSpec] = {
    C.POST_ACCEL: CommandSpec(0, 6, False, "Ax, Ay, Az raw counts (no accelerometer model here)"),
    C.POST_MAG: CommandSpec(0, 6, False, "Mx, My, Mz raw counts (no magnetometer model here)"),
    C.POST_HEADING: CommandSpec(0, 6, True, "heading, pitch, roll, tenths of a degree"),
    C.POST_TILT: CommandSpec(0, 6, True, "pitch, roll (tenths of a degree), temperature (tenths of a deg C)"),
    C.POST_OP_MODE1: CommandSpec(0, 1, True, "operational mode register 1"),
    C.ENTER_USER_CALIBRATION: CommandSpec(0, 0, True, "enter user calibration mode (no reply)"),
    C.ORIENT_LEVEL: CommandSpec(0, 0, True, "orientation level: x forward, +z up (default)"),
    C.ORIENT_UPRIGHT_EDGE: CommandSpec(0, 0, True, "orientation upright edge: y forward, +x up"),
    C.ORIENT_UPRIGHT_FRONT: CommandSpec(0, 0, True, "orientation upright front: z forward, -y up"),
    C.ENTER_RUN_MODE: CommandSpec(0, 0, True, "enter run mode (from standby)"),
    C.ENTER_STANDBY_MODE: CommandSpec(0, 0, True, "enter standby mode (from run)"),
    C.EXIT_USER_CALIBRATION: CommandSpec(0, 0, True, "exit user calibration mode"),
    C.RESET: CommandSpec(0, 0, True, "reset the processor"),
    C.ENTER_SLEEP_MODE: CommandSpec(0, 0, True, "enter sleep mode (from run)"),
    C.EXIT_SLEEP_MODE: CommandSpec(0, 0, True, "exit sleep mode (to standby)"),
    C.READ_EEPROM: CommandSpec(1, 1, False, "read one EEPROM byte (address follows)"),
    C.WRITE_EEPROM: CommandSpec(2, 0, False, "write one EEPROM byte (address and data follow)"),
}

# Operational mode register 1 bits (datasheet): run, standby, and the three orientations.
OPMODE_LEVEL, OPMODE_UPRIGHT_EDGE, OPMODE_UPRIGHT_FRONT = 0x01, 0x02, 0x04
OPMODE_STANDBY, OPMODE_RUN = 0x08, 0x10


def command_from_byte(value: int) -> Hmc6343Command:
    """The command for a byte; :class:`UnsupportedCommandError` for a byte that is not an HMC6343 command."""
    try:
        return Hmc6343Command(value)
    except ValueError:
        allowed = ", ".join(f"0x{c:02X}" for c in Hmc6343Command)
        raise UnsupportedCommandError(
            f"HMC6343 command byte 0x{value:02X} is not a command; known: {allowed}", command=value
        ) from None


@dataclass(frozen=True, slots=True)
class Hmc6343Attitude:
    """A post-heading answer in radians, in the chip's own senses (see the module docstring)."""

    heading_rad: float
    """Clockwise from magnetic north, [0, 2 pi)."""
    pitch_rad: float
    """Positive bow up, [-pi/2, pi/2]."""
    roll_rad: float
    """Positive starboard side down, [-pi/2, pi/2]."""


def _tenths(what: str, v_rad: float, lo: int, hi: int) -> int:
    if not isinstance(v_rad, int | float) or not math.isfinite(v_rad):
        raise ResponseError(f"HMC6343 {what} = {v_rad!r} rad: must be finite")
    t = round(v_rad / TENTH_DEG_RAD)
    if not lo <= t <= hi:
        raise ResponseError(
            f"HMC6343 {what} = {math.degrees(v_rad):.1f} deg: must be in [{lo / 10:g}, {hi / 10:g}] deg"
        )
    return t


def encode_heading(att: Hmc6343Attitude) -> bytes:
    """The 6-byte answer to 0x50: heading (wrapped to 0-3599), pitch, roll, big-endian tenths of a degree.

    Raises :class:`ResponseError` for a non-finite value or pitch/roll beyond +-90 degrees.
    """
    if not isinstance(att.heading_rad, int | float) or not math.isfinite(att.heading_rad):
        raise ResponseError(f"HMC6343 heading = {att.heading_rad!r} rad: must be finite")
    heading = round(wrap_2pi(att.heading_rad) / TENTH_DEG_RAD) % 3600
    pitch = _tenths("pitch", att.pitch_rad, -TILT_MAX_TENTHS, TILT_MAX_TENTHS)
    roll = _tenths("roll", att.roll_rad, -TILT_MAX_TENTHS, TILT_MAX_TENTHS)
    return _BE3.pack(heading, pitch, roll)


def _check_len(what: str, data: bytes | bytearray) -> None:
    if len(data) != RESPONSE_LEN:
        raise ResponseError(f"HMC6343 {what} response has {len(data)} bytes: must be exactly {RESPONSE_LEN}")


def _check_tilt(what: str, tenths: int) -> None:
    if not -TILT_MAX_TENTHS <= tenths <= TILT_MAX_TENTHS:
        raise ResponseError(f"HMC6343 {what} = {tenths} tenths of a degree: must be in [-900, 900]")


def decode_heading(data: bytes | bytearray) -> Hmc6343Attitude:
    """Decode a 6-byte 0x50 answer; :class:`ResponseError` on a wrong length or an out-of-range value."""
    _check_len("post-heading", data)
    heading, pitch, roll = _BE3.unpack(bytes(data))
    if heading > 3600:
        raise ResponseError(f"HMC6343 heading = {heading} tenths of a degree: must be in [0, 3600]")
    _check_tilt("pitch", pitch)
    _check_tilt("roll", roll)
    return Hmc6343Attitude(
        heading_rad=(heading % 3600) * TENTH_DEG_RAD, pitch_rad=pitch * TENTH_DEG_RAD, roll_rad=roll * TENTH_DEG_RAD
    )


@dataclass(frozen=True, slots=True)
class Hmc6343Tilt:
    """A post-tilt (0x55) answer: pitch and roll (rad, chip senses) and the chip temperature (deg C)."""

    pitch_rad: float
    roll_rad: float
    temperature_c: float


def encode_tilt(tilt: Hmc6343Tilt) -> bytes:
    """The 6-byte answer to 0x55: pitch, roll (tenths of a degree), temperature (tenths of a deg C)."""
    pitch = _tenths("pitch", tilt.pitch_rad, -TILT_MAX_TENTHS, TILT_MAX_TENTHS)
    roll = _tenths("roll", tilt.roll_rad, -TILT_MAX_TENTHS, TILT_MAX_TENTHS)
    if not math.isfinite(tilt.temperature_c) or not -40.0 <= tilt.temperature_c <= 85.0:
        raise ResponseError(f"HMC6343 temperature = {tilt.temperature_c!r} deg C: must be in [-40, 85]")
    return _BE3S.pack(pitch, roll, round(tilt.temperature_c * 10.0))


def decode_tilt(data: bytes | bytearray) -> Hmc6343Tilt:
    """Decode a 6-byte 0x55 answer."""
    _check_len("post-tilt", data)
    pitch, roll, temp = _BE3S.unpack(bytes(data))
    _check_tilt("pitch", pitch)
    _check_tilt("roll", roll)
    return Hmc6343Tilt(pitch * TENTH_DEG_RAD, roll * TENTH_DEG_RAD, temp / 10.0)


def imu_reading_from_hmc6343(
    att: Hmc6343Attitude, stamp_s: float, *, variation_rad: float = 0.0, yaw_sigma_rad: float = math.radians(2.0)
) -> ImuReading:
    """REP-103 reading from a compass answer: true heading = magnetic + variation (east positive)."""
    return ImuReading(
        stamp_s=stamp_s,
        yaw_enu_rad=yaw_ned_to_yaw_enu(att.heading_rad + variation_rad),
        pitch_rad=-att.pitch_rad,
        roll_rad=att.roll_rad,
        yaw_sigma_rad=yaw_sigma_rad,
    )


def hmc6343_from_imu_reading(reading: ImuReading, *, variation_rad: float = 0.0) -> Hmc6343Attitude:
    """What the compass reports for a REP-103 reading (magnetic heading = true - variation)."""
    return Hmc6343Attitude(
        heading_rad=wrap_2pi(yaw_enu_to_yaw_ned(reading.yaw_enu_rad) - variation_rad),
        pitch_rad=-reading.pitch_rad,
        roll_rad=reading.roll_rad,
    )


class Hmc6343Responder:
    """The compass side of the link: command bytes in, answer bytes out, from the latest attitude.

    Set :attr:`attitude` (and :attr:`temperature_c`) as the boat moves, then
    :meth:`feed` whatever bytes arrived. Argument bytes of multi-byte commands are
    consumed even when split across reads, so they are never mistaken for commands.
    """

    def __init__(self, attitude: Hmc6343Attitude | None = None, *, temperature_c: float = 20.0) -> None:
        self.attitude = attitude or Hmc6343Attitude(0.0, 0.0, 0.0)
        self.temperature_c = temperature_c
        self.opmode1 = OPMODE_RUN | OPMODE_LEVEL
        self.answered = 0
        self.rejected = 0
        self._pending: Hmc6343Command | None = None
        self._args = bytearray()

    def feed(self, data: bytes | bytearray) -> tuple[bytes, list[Hmc6343Error]]:
        """Process command bytes; return the bytes to send back and the errors for commands not answered.

        Never raises: an unknown or unemulated command gives an :class:`UnsupportedCommandError`,
        an attitude that cannot be encoded a :class:`ResponseError`, and no reply bytes.
        """
        out = bytearray()
        errors: list[Hmc6343Error] = []
        for b in bytes(data):
            if self._pending is not None:
                self._args.append(b)
                if len(self._args) < COMMANDS[self._pending].arg_len:
                    continue
                cmd, self._pending = self._pending, None
                self._args.clear()
                errors.append(self._reject(cmd))
                continue
            try:
                cmd = command_from_byte(b)
            except UnsupportedCommandError as err:
                self.rejected += 1
                errors.append(err)
                continue
            spec = COMMANDS[cmd]
            if spec.arg_len:
                self._pending = cmd
            elif not spec.answered:
                errors.append(self._reject(cmd))
            else:
                try:
                    out += self.answer(cmd)
                except ResponseError as err:
                    self.rejected += 1
                    errors.append(err)
        return bytes(out), errors

    def answer(self, cmd: Hmc6343Command) -> bytes:
        """The reply to one command: 6 bytes for the posts, 1 for the op mode, b'' for mode commands.

        Raises :class:`UnsupportedCommandError` for a command this emulation does not answer,
        and :class:`ResponseError` when the current attitude cannot be encoded (NaN, tilt > 90 deg).
        """
        if not COMMANDS[cmd].answered:
            raise self._reject(cmd)
        post = _POSTS.get(cmd)
        if post is None:
            self._apply_mode(cmd)
            reply = b""
        else:
            reply = post(self)
        self.answered += 1
        return reply

    def _apply_mode(self, cmd: Hmc6343Command) -> None:
        orient = {
            C.ORIENT_LEVEL: OPMODE_LEVEL,
            C.ORIENT_UPRIGHT_EDGE: OPMODE_UPRIGHT_EDGE,
            C.ORIENT_UPRIGHT_FRONT: OPMODE_UPRIGHT_FRONT,
        }
        run = {
            C.ENTER_RUN_MODE: OPMODE_RUN,
            C.ENTER_STANDBY_MODE: OPMODE_STANDBY,
            C.EXIT_SLEEP_MODE: OPMODE_STANDBY,
            C.ENTER_SLEEP_MODE: 0,
            C.RESET: OPMODE_RUN,
        }
        if cmd in orient:
            self.opmode1 = (self.opmode1 & ~0x07) | orient[cmd]
        if cmd in run:
            self.opmode1 = (self.opmode1 & ~(OPMODE_RUN | OPMODE_STANDBY)) | run[cmd]

    def _reject(self, cmd: Hmc6343Command) -> UnsupportedCommandError:
        self.rejected += 1
        answered = ", ".join(f"0x{c:02X}" for c, s in COMMANDS.items() if s.answered and s.response_len)
        return UnsupportedCommandError(
            f"HMC6343 command 0x{cmd:02X} ({cmd.name}: {COMMANDS[cmd].meaning}) is not emulated; "
            f"answered: {answered} and the mode commands",
            command=int(cmd),
        )


def _post_heading(r: Hmc6343Responder) -> bytes:
    return encode_heading(r.attitude)


def _post_tilt(r: Hmc6343Responder) -> bytes:
    return encode_tilt(Hmc6343Tilt(r.attitude.pitch_rad, r.attitude.roll_rad, r.temperature_c))


def _post_opmode(r: Hmc6343Responder) -> bytes:
    return bytes([r.opmode1])


_POSTS = {C.POST_HEADING: _post_heading, C.POST_TILT: _post_tilt, C.POST_OP_MODE1: _post_opmode}
"""Answered commands that send data back, and how."""
