"""The Mia hand's ASCII serial protocol: command and reply messages, encoding and strict parsing.

Commands (host -> hand) are 16 ASCII characters followed by ``*`` and CR; the layouts follow
Prensilia's public driver (``mia_hand_driver/src/cpp_driver.cpp``, BSD): ``@2P+012840......``
moves motor 2 (MRL) to position 128 (template ``@<id>P<sign>0<3 digits>40......``).
Replies (hand -> host) are lines ending in LF whose value fields sit at the byte positions that
the driver's parser reads (``mia_hand_driver/src/serial_port.cpp``): a tag at 0, then fields
of a sign and five digits at 6, 15, 24, ... (every 9 bytes). The filler bytes are not published;
this module writes spaces and accepts any printable ASCII there.

Every parser raises :class:`~prosthesis_grasp.errors.ProtocolError` (never anything else) on a
malformed line: wrong length, unknown tag or id, bad digits, out-of-range values.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from prosthesis_grasp._checks import check_choice
from prosthesis_grasp.errors import ConfigError, ProtocolError
from prosthesis_grasp.hardware.transmission import MAX_SPEED_UNITS, MOTOR_IDS, MOTOR_NAMES

__all__ = [
    "COMMAND_BYTES",
    "COMMAND_TERMINATOR",
    "GRASP_CODES",
    "REPLY_TERMINATOR",
    "STREAM_CODES",
    "AnalogReply",
    "Command",
    "CurrentReply",
    "ForceCommand",
    "GraspCommand",
    "KeepAliveCommand",
    "LineFramer",
    "PluggedReply",
    "PositionCommand",
    "PositionReply",
    "Reply",
    "SpeedCommand",
    "SpeedReply",
    "StreamCommand",
    "encode_command",
    "encode_reply",
    "parse_command",
    "parse_reply",
]

#: Bytes that end a command (cpp_driver.cpp / serial_port.cpp sendCommand: '*' then CR).
COMMAND_TERMINATOR = b"*\r"
#: Byte that ends a reply line (serial_port.cpp parseStream: ReadLine up to '\n').
REPLY_TERMINATOR = b"\n"
#: Preset grasp letters (docs/MIA_HAND.md: C, L, P, S, T).
GRASP_CODES: dict[str, str] = {
    "cylindrical": "C",
    "lateral": "L",
    "pinch": "P",
    "spherical": "S",
    "tridigital": "T",
}
#: Stream switch letters (docs/MIA_HAND.md: @ADP, @ADS, @ADA, @ADC).
STREAM_CODES: dict[str, str] = {"positions": "P", "speeds": "S", "analog": "A", "currents": "C"}
_GRASP_ACTIONS: dict[str, str] = {"close": "A", "open": "a", "partial": "M"}
_COMMAND_LENGTH = 16
#: Bytes of every command on the line: 16 characters, then the terminator.
COMMAND_BYTES = _COMMAND_LENGTH + len(COMMAND_TERMINATOR)
_KEEP_ALIVE_BODY = "@?AreYouPlugged?"
_ID_TO_MOTOR = {str(v): k for k, v in MOTOR_IDS.items()}
# Reply value ranges: positions as commanded (docs/MIA_HAND.md), speeds two digits as read by
# serial_port.cpp, currents 0-1024 in magnitude (docs/MIA_HAND.md), strain gauges four digits.
_POSITION_MAX = 255
_SPEED_MAX = 99
_CURRENT_MAX = 1024
_ANALOG_MAX = 9999


# --------------------------------------------------------------------------- commands


@dataclass(frozen=True)
class PositionCommand:
    """Move one motor to a position (motor units; [0, 255], index [-255, 255])."""

    motor: str
    position: int

    def __post_init__(self) -> None:
        check_choice("motor", self.motor, MOTOR_NAMES)
        low = -255 if self.motor == "index" else 0
        _check_int(f"{self.motor} position", self.position, low, 255, "motor units")


@dataclass(frozen=True)
class SpeedCommand:
    """Run one motor at a signed speed (speed units, |speed| <= 90)."""

    motor: str
    speed: int

    def __post_init__(self) -> None:
        check_choice("motor", self.motor, MOTOR_NAMES)
        _check_int(f"{self.motor} speed", self.speed, -MAX_SPEED_UNITS, MAX_SPEED_UNITS, "units")


@dataclass(frozen=True)
class ForceCommand:
    """Set one finger's force reference (firmware units 0-99; cpp_driver.cpp setFingerFor)."""

    motor: str
    force: int

    def __post_init__(self) -> None:
        check_choice("motor", self.motor, MOTOR_NAMES)
        _check_int(f"{self.motor} force", self.force, 0, 99, "units")


@dataclass(frozen=True)
class GraspCommand:
    """Run a preset grasp: ``close``, ``open``, or ``partial`` closure to ``percent`` (0-100)."""

    grasp: str
    action: str
    percent: int = 100

    def __post_init__(self) -> None:
        check_choice("grasp", self.grasp, GRASP_CODES)
        check_choice("grasp action", self.action, _GRASP_ACTIONS)
        _check_int("grasp percent", self.percent, 0, 100, "%")
        if self.action != "partial" and self.percent != 100:
            raise ConfigError(
                f"grasp percent applies to action 'partial' only; got {self.percent} for "
                f"action {self.action!r} (use 100)"
            )


@dataclass(frozen=True)
class StreamCommand:
    """Switch a reply stream on or off (positions, speeds, analog strain gauges, currents)."""

    stream: str
    on: bool

    def __post_init__(self) -> None:
        check_choice("stream", self.stream, STREAM_CODES)
        if not isinstance(self.on, bool):
            raise ConfigError(f"stream switch must be a bool; got {self.on!r}")


@dataclass(frozen=True)
class KeepAliveCommand:
    """The connection check ``@?AreYouPlugged?`` the host sends every 500 ms."""


Command = (
    PositionCommand | SpeedCommand | ForceCommand | GraspCommand | StreamCommand | KeepAliveCommand
)


def _check_int(name: str, value: object, low: int, high: int, unit: str) -> None:
    if isinstance(value, bool) or not isinstance(value, int):
        raise ConfigError(f"{name} must be an int; got {value!r}")
    if not low <= value <= high:
        raise ConfigError(f"{name} must lie in [{low}, {high}] {unit}; got {value}")


def _sign(value: int) -> str:
    return "-" if value < 0 else "+"


def encode_command(command: Command) -> bytes:
    """Return the bytes of a command, terminator included (18 bytes)."""
    if isinstance(command, PositionCommand):
        p = command.position
        body = f"@{MOTOR_IDS[command.motor]}P{_sign(p)}0{abs(p):03d}40......"
    elif isinstance(command, SpeedCommand):
        s = command.speed
        body = f"@{MOTOR_IDS[command.motor]}S{_sign(s)}....{abs(s):02d}50...."
    elif isinstance(command, ForceCommand):
        body = f"@{MOTOR_IDS[command.motor]}F+....{command.force:02d}80...."
    elif isinstance(command, GraspCommand):
        action = _GRASP_ACTIONS[command.action]
        body = f"@AG{GRASP_CODES[command.grasp]}{action}{command.percent:03d}50......"
    elif isinstance(command, StreamCommand):
        body = f"@AD{STREAM_CODES[command.stream]}{int(command.on)}..........."
    elif isinstance(command, KeepAliveCommand):
        body = _KEEP_ALIVE_BODY
    else:
        raise ConfigError(f"not a Mia command: {command!r}")
    return body.encode("ascii") + COMMAND_TERMINATOR


def _digits(text: str, what: str, line: str) -> int:
    if len(text) == 0 or not (text.isascii() and text.isdigit()):
        raise ProtocolError(f"{what}: expected decimal digits, got {text!r} in line {line!r}")
    return int(text)


def _expect(text: str, template: str, what: str, line: str) -> None:
    if text != template:
        raise ProtocolError(f"{what}: expected {template!r}, got {text!r} in line {line!r}")


def _signed(sign: str, magnitude: int, what: str, line: str) -> int:
    if sign not in "+-" or len(sign) != 1:
        raise ProtocolError(f"{what}: sign must be '+' or '-', got {sign!r} in line {line!r}")
    return -magnitude if sign == "-" else magnitude


def parse_command(data: bytes) -> Command:
    """Parse one command (with or without its ``*``/CR terminator) as the hand would.

    Raises:
        ProtocolError: wrong length, unknown motor id, command letter, grasp or stream, bad
            template bytes or digits, or a value out of range.
    """
    if data.endswith(b"\r"):
        data = data[:-1]
    if data.endswith(b"*"):
        data = data[:-1]
    try:
        line = data.decode("ascii")
    except UnicodeDecodeError as exc:
        raise ProtocolError(f"command is not ASCII: {data!r}") from exc
    if len(line) != _COMMAND_LENGTH:
        raise ProtocolError(
            f"command must be {_COMMAND_LENGTH} characters before '*'; got {len(line)}: {line!r}"
        )
    if line[0] != "@":
        raise ProtocolError(f"command must start with '@'; got {line!r}")
    if line == _KEEP_ALIVE_BODY:
        return KeepAliveCommand()
    try:
        if line[1] == "A":
            return _parse_all_command(line)
        return _parse_motor_command(line)
    except ConfigError as exc:
        raise ProtocolError(f"command {line!r} is out of range: {exc}") from exc


def _parse_motor_command(line: str) -> Command:
    motor = _ID_TO_MOTOR.get(line[1])
    if motor is None:
        raise ProtocolError(f"unknown motor id {line[1]!r} in {line!r}; ids are 1, 2, 3 or A")
    kind = line[2]
    if kind == "P":
        _expect(line[4], "0", "position padding", line)
        _expect(line[8:], "40......", "position template", line)
        value = _signed(line[3], _digits(line[5:8], "position", line), "position", line)
        return PositionCommand(motor, value)
    if kind == "S":
        _expect(line[4:8], "....", "speed template", line)
        _expect(line[10:], "50....", "speed template", line)
        value = _signed(line[3], _digits(line[8:10], "speed", line), "speed", line)
        return SpeedCommand(motor, value)
    if kind == "F":
        _expect(line[3:8], "+....", "force template", line)
        _expect(line[10:], "80....", "force template", line)
        return ForceCommand(motor, _digits(line[8:10], "force", line))
    raise ProtocolError(f"unknown motor command {kind!r} in {line!r}; commands are P, S, F")


def _parse_all_command(line: str) -> Command:
    if line[2] == "G":
        grasps = {v: k for k, v in GRASP_CODES.items()}
        actions = {v: k for k, v in _GRASP_ACTIONS.items()}
        grasp = grasps.get(line[3])
        action = actions.get(line[4])
        if grasp is None or action is None:
            raise ProtocolError(f"unknown grasp {line[3]!r} or action {line[4]!r} in {line!r}")
        _expect(line[8:], "50......", "grasp template", line)
        return GraspCommand(grasp, action, _digits(line[5:8], "grasp percent", line))
    if line[2] == "D":
        streams = {v: k for k, v in STREAM_CODES.items()}
        stream = streams.get(line[3])
        if stream is None:
            raise ProtocolError(f"unknown stream {line[3]!r} in {line!r}; streams are P, S, A, C")
        if line[4] not in "01":
            raise ProtocolError(f"stream switch must be 0 or 1; got {line[4]!r} in {line!r}")
        _expect(line[5:], "...........", "stream template", line)
        return StreamCommand(stream, line[4] == "1")
    raise ProtocolError(f"unknown command {line[:3]!r} in {line!r}; known: @AG, @AD, @<id>P/S/F")


# --------------------------------------------------------------------------- replies


@dataclass(frozen=True)
class _Triple:
    """Base of the per-motor replies: one value per motor (thumb, mrl, index)."""

    thumb: int
    mrl: int
    index: int

    TAG: ClassVar[str] = ""
    LIMIT: ClassVar[int] = 0

    def __post_init__(self) -> None:
        for name in MOTOR_NAMES:
            value = getattr(self, name)
            _check_int(f"{self.TAG!r} reply {name}", value, -self.LIMIT, self.LIMIT, "")

    def values(self) -> tuple[int, int, int]:
        """Return the values in (thumb, mrl, index) order."""
        return (self.thumb, self.mrl, self.index)


@dataclass(frozen=True)
class PositionReply(_Triple):
    """Motor positions (motor units), stream ``e``."""

    TAG: ClassVar[str] = "e"
    LIMIT: ClassVar[int] = _POSITION_MAX


@dataclass(frozen=True)
class SpeedReply(_Triple):
    """Motor speeds (speed units), stream ``s``."""

    TAG: ClassVar[str] = "s"
    LIMIT: ClassVar[int] = _SPEED_MAX


@dataclass(frozen=True)
class CurrentReply(_Triple):
    """Motor currents (firmware units, 0-1024 in magnitude), stream ``c``."""

    TAG: ClassVar[str] = "c"
    LIMIT: ClassVar[int] = _CURRENT_MAX


#: Field order of the ``a`` line (serial_port.cpp and cpp_driver.cpp getFingerSgRaw, ids 0-5).
ANALOG_FIELDS = (
    "mrl_normal",
    "index_tangential",
    "index_normal",
    "thumb_normal",
    "thumb_tangential",
    "mrl_tangential",
)


@dataclass(frozen=True)
class AnalogReply:
    """Raw strain gauges (ADC counts), normal and tangential per finger, stream ``a``."""

    mrl_normal: int
    index_tangential: int
    index_normal: int
    thumb_normal: int
    thumb_tangential: int
    mrl_tangential: int

    TAG: ClassVar[str] = "a"

    def __post_init__(self) -> None:
        for name in ANALOG_FIELDS:
            _check_int(f"'a' reply {name}", getattr(self, name), -_ANALOG_MAX, _ANALOG_MAX, "")

    def values(self) -> tuple[int, ...]:
        """Return the values in wire order (:data:`ANALOG_FIELDS`)."""
        return tuple(getattr(self, name) for name in ANALOG_FIELDS)

    def normal_tangential(self) -> tuple[tuple[int, int], tuple[int, int], tuple[int, int]]:
        """Return ``((normal, tangential) for thumb, mrl, index)``."""
        return (
            (self.thumb_normal, self.thumb_tangential),
            (self.mrl_normal, self.mrl_tangential),
            (self.index_normal, self.index_tangential),
        )


@dataclass(frozen=True)
class PluggedReply:
    """The answer to a keep-alive: a line starting ``<?`` (serial_port.cpp)."""


Reply = PositionReply | SpeedReply | CurrentReply | AnalogReply | PluggedReply
_TRIPLES: dict[str, type[PositionReply | SpeedReply | CurrentReply]] = {
    cls.TAG: cls for cls in (PositionReply, SpeedReply, CurrentReply)
}
_PLUGGED_LINE = "<?AreYouPlugged?"


def encode_reply(reply: Reply) -> bytes:
    """Return the bytes of a reply line, LF included."""
    if isinstance(reply, PluggedReply):
        return _PLUGGED_LINE.encode("ascii") + REPLY_TERMINATOR
    if isinstance(reply, AnalogReply | _Triple):
        fields = "   ".join(f"{_sign(v)}{abs(v):05d}" for v in reply.values())
        return f"{reply.TAG}     {fields}".encode("ascii") + REPLY_TERMINATOR
    raise ConfigError(f"not a Mia reply: {reply!r}")


def _parse_fields(line: str, count: int) -> list[int]:
    expected = 6 + 9 * count - 3
    if len(line) != expected:
        raise ProtocolError(
            f"{line[:1]!r} reply must be {expected} characters; got {len(line)}: {line!r}"
        )
    if not line.isascii() or not line.isprintable():
        raise ProtocolError(f"reply has non-printable characters: {line!r}")
    values = []
    for k in range(count):
        start = 6 + 9 * k
        magnitude = _digits(line[start + 1 : start + 6], f"field {k}", line)
        values.append(_signed(line[start], magnitude, f"field {k}", line))
    return values


def parse_reply(data: bytes) -> Reply:
    """Parse one reply line (with or without its CR/LF).

    Raises:
        ProtocolError: not ASCII, unknown tag, wrong length, bad digits or out-of-range values.
    """
    data = data.rstrip(b"\r\n")
    try:
        line = data.decode("ascii")
    except UnicodeDecodeError as exc:
        raise ProtocolError(f"reply is not ASCII: {data!r}") from exc
    if line.startswith("<?"):
        return PluggedReply()
    tag = line[:1]
    try:
        if tag in _TRIPLES:
            return _TRIPLES[tag](*_parse_fields(line, 3))
        if tag == AnalogReply.TAG:
            return AnalogReply(*_parse_fields(line, 6))
    except ConfigError as exc:
        raise ProtocolError(f"reply {line!r} is out of range: {exc}") from exc
    raise ProtocolError(f"unknown reply tag {tag!r} in {line!r}; tags are e, s, c, a, <?")


# --------------------------------------------------------------------------- framing


class LineFramer:
    """Split a byte stream into lines at a terminator byte, dropping (and counting) overlong ones.

    Args:
        terminator: the byte that ends a line (``b"\\n"`` for replies, ``b"\\r"`` for commands).
        max_length: longest line kept, bytes; longer ones are discarded up to the next
            terminator and counted in :attr:`overflows`.
    """

    def __init__(self, terminator: bytes, max_length: int = 128) -> None:
        if len(terminator) != 1:
            raise ConfigError(f"terminator must be one byte; got {terminator!r}")
        if max_length < 1:
            raise ConfigError(f"max_length must be >= 1 byte; got {max_length}")
        self._terminator = terminator
        self._max_length = max_length
        self._buffer = bytearray()
        self._discarding = False
        self.overflows = 0

    def feed(self, data: bytes) -> list[bytes]:
        """Add bytes; return the complete lines (terminator removed) in order."""
        lines: list[bytes] = []
        self._buffer.extend(data)
        while True:
            end = self._buffer.find(self._terminator)
            if end < 0:
                break
            line = bytes(self._buffer[:end])
            del self._buffer[: end + 1]
            if self._discarding:
                self._discarding = False
                continue
            if len(line) > self._max_length:
                self.overflows += 1
                continue
            lines.append(line)
        if len(self._buffer) > self._max_length:
            if not self._discarding:
                self.overflows += 1
            self._discarding = True
            self._buffer.clear()
        return lines
