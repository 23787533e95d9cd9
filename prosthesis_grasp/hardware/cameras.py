"""Depth cameras for the bridge: one frame type, a protocol, a RealSense source, recordings.

A :class:`DepthFrame` is what every source gives the bridge's perception: a float32 depth image
in metres ``(height, width)`` (planar depth ``Z`` along the optical axis, 0 for no data), the
:class:`~prosthesis_grasp.perception.intrinsics.Intrinsics` it was taken with (image frame of
that module: ``X`` right, ``Y`` down, ``Z`` forward) and a timestamp in seconds.

Sources implement :class:`DepthCamera` (``start``, ``read``, ``close``, a context manager):

- :class:`RealSenseDepthCamera`: an Intel RealSense through
  :class:`~prosthesis_grasp.perception.real.RealSenseCamera` (the ``realsense`` extra), depth
  scale applied, intrinsics read from the stream.
- :class:`ReplayCamera`: frames written by :class:`DepthRecorder`, played back in order (for
  bench tests without a camera).

On-disk format of a recording (a directory; :class:`DepthRecorder` writes it, :class:`ReplayCamera`
reads it)::

    DIR/camera.json         the metadata below
    DIR/timestamps.npy      float64 (frame_count,), each frame's timestamp (s)
    DIR/frames/000000.npy   float32 (height, width) depth (m), one file per frame, numbered
    DIR/frames/000001.npy   from 0 with six digits
    ...

``camera.json`` holds ``version`` (1), ``camera`` (the camera preset name, e.g.
``"picoflexx"``: its range and noise figures), ``intrinsics`` (``width``, ``height``, ``fx``,
``fy``, ``cx``, ``cy`` in px), ``mount`` (the camera-to-hand mount: ``link``, ``pos`` (m) and
``quat`` (w, x, y, z) of the MuJoCo camera frame, which looks along its ``-z`` with ``+y`` up,
in that link's frame, as :class:`~prosthesis_grasp.hands.spec.Mount`), ``depth_units`` (``"m"``),
``depth_dtype`` (``"float32"``) and ``frame_count``; ``hand`` (the hand's name) is optional.

Frames are stored as float32 metres, not uint16 millimetres: a frame is kept exactly as the
bridge's perception saw it, whatever its source (a simulated render has no millimetre grid; a
RealSense D405's unit is 0.1 mm), so a replay is bit for bit the recorded run; the cost is twice
the disk space of uint16 (64 x 48 px: 12 kB per frame).
"""

from __future__ import annotations

import json
import logging
import os
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, NamedTuple, Protocol, Self, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from prosthesis_grasp._checks import check_positive
from prosthesis_grasp.errors import ConfigError, DataFormatError, HardwareError
from prosthesis_grasp.hands.spec import Mount
from prosthesis_grasp.perception.intrinsics import Intrinsics
from prosthesis_grasp.transforms import Pose

logger = logging.getLogger(__name__)

__all__ = [
    "CAMERA_FILE",
    "CAMERA_KINDS",
    "FORMAT_VERSION",
    "FRAMES_DIR",
    "TIMESTAMPS_FILE",
    "CameraOption",
    "DepthCamera",
    "DepthFrame",
    "DepthRecorder",
    "RealSenseDepthCamera",
    "ReplayCamera",
    "ReplayEndedError",
    "as_depth_frame",
    "frame_path",
    "open_depth_camera",
    "parse_camera_option",
]

#: Version of the recording format written by :class:`DepthRecorder`.
FORMAT_VERSION = 1
#: The recording's metadata file.
CAMERA_FILE = "camera.json"
#: The recording's timestamps file.
TIMESTAMPS_FILE = "timestamps.npy"
#: The recording's frame directory.
FRAMES_DIR = "frames"
#: Keys ``camera.json`` must hold.
REQUIRED_KEYS = (
    "version",
    "camera",
    "intrinsics",
    "mount",
    "depth_units",
    "depth_dtype",
    "frame_count",
)
_INTRINSIC_KEYS = ("width", "height", "fx", "fy", "cx", "cy")
_MOUNT_KEYS = ("link", "pos", "quat")
#: The one stored depth type, little-endian float32.
_DTYPE = np.dtype("<f4")
#: What a recording directory holds, for messages.
_LAYOUT = (
    f"a recording holds {CAMERA_FILE}, {TIMESTAMPS_FILE} and {FRAMES_DIR}/000000.npy, ... "
    "(written by DepthRecorder)"
)
#: The ``--camera`` choices of the bridge.
CAMERA_KINDS = ("sim", "realsense", "replay")


def frame_path(directory: str | os.PathLike[str], index: int) -> Path:
    """The path of frame ``index`` (from 0) of the recording in ``directory``."""
    return Path(directory) / FRAMES_DIR / f"{index:06d}.npy"


@dataclass(frozen=True)
class DepthFrame:
    """One depth image with its intrinsics and time.

    Attributes:
        depth: planar depth (m) ``(height, width)`` float32, 0 for no data; finite and >= 0.
            A float64 array is converted; the frame keeps its own read-only copy.
        intrinsics: the image's intrinsics (px).
        timestamp: seconds; the source says on which clock (RealSense: the host's
            ``time.monotonic()`` when the frame arrived; replay: the recorded value).

    Raises:
        ConfigError: a depth of another shape than the intrinsics', or negative or non-finite
            values.
    """

    depth: NDArray[np.float32]
    intrinsics: Intrinsics
    timestamp: float

    def __post_init__(self) -> None:
        if not isinstance(self.intrinsics, Intrinsics):
            raise ConfigError(
                f"depth frame intrinsics must be an Intrinsics; got {type(self.intrinsics)!r}"
            )
        depth = np.array(self.depth, dtype=np.float32, copy=True)
        if depth.shape != self.intrinsics.shape:
            raise ConfigError(
                f"depth image must have shape {self.intrinsics.shape} (height, width) for its "
                f"intrinsics; got {depth.shape}"
            )
        # Two reductions catch NaN (min is NaN), negative and infinite depths.
        low, high = float(depth.min()), float(depth.max())
        if not (low >= 0.0 and np.isfinite(high)):
            raise ConfigError(
                f"depth values must be finite and >= 0 m (0 for no data); got values in "
                f"[{low!r}, {high!r}] m"
            )
        depth.flags.writeable = False
        object.__setattr__(self, "depth", depth)
        stamp = float(self.timestamp)
        if not np.isfinite(stamp):
            raise ConfigError(f"depth frame timestamp must be finite s; got {self.timestamp!r}")
        object.__setattr__(self, "timestamp", stamp)


@runtime_checkable
class DepthCamera(Protocol):
    """A source of depth frames.

    Attributes:
        camera_name: the camera preset (``perception.camera.CAMERA_PRESETS``) whose range and
            noise figures describe the sensor.
    """

    camera_name: str

    def start(self) -> Self:
        """Start streaming (or open the recording); return the camera."""
        ...

    def read(self, timeout_s: float = 1.0) -> DepthFrame:
        """The next frame, waiting up to ``timeout_s``.

        Raises:
            HardwareError: not started, or no frame within the timeout.
        """
        ...

    def close(self) -> None:
        """Stop and release the device (safe to call twice)."""
        ...

    def __enter__(self) -> Self: ...

    def __exit__(self, *exc: object) -> None: ...


class ReplayEndedError(HardwareError):
    """A :class:`ReplayCamera` without ``loop`` has played every frame."""


def _timeout_ms(timeout_s: float) -> int:
    return max(1, round(check_positive("camera read timeout", timeout_s, unit="s") * 1000.0))


class RealSenseDepthCamera:
    """An Intel RealSense depth stream as a :class:`DepthCamera` (the ``realsense`` extra).

    Args:
        width: depth stream width (px).
        height: depth stream height (px).
        fps: frame rate (Hz).
        serial: the device's serial number; the first device if ``None``.
        camera_name: the preset describing the sensor (default ``realsense_d415``).

    Raises:
        MissingExtraError: ``pyrealsense2`` is not installed (raised here, before anything
            moves).
    """

    def __init__(
        self,
        width: int = 640,
        height: int = 480,
        fps: int = 30,
        serial: str | None = None,
        camera_name: str = "realsense_d415",
    ) -> None:
        from prosthesis_grasp.perception.real import RealSenseCamera

        self.camera_name = camera_name
        self.device = RealSenseCamera(width, height, fps, serial)
        self._scale: np.float32 | None = None

    def start(self) -> Self:
        """Start the stream; reads the intrinsics and the depth scale.

        Raises:
            HardwareError: no device, or the stream could not start.
        """
        self.device.start()
        assert self.device.depth_scale is not None  # set by start()
        self._scale = np.float32(self.device.depth_scale)
        logger.info(
            "RealSense depth stream: %s, %.6g m per unit", self.device.intrinsics, self._scale
        )
        return self

    def read(self, timeout_s: float = 1.0) -> DepthFrame:
        """The next frame in metres (raw units times the depth scale, in float32).

        Raises:
            HardwareError: not started, or no frame within ``timeout_s``.
        """
        raw = self.device.read_raw(_timeout_ms(timeout_s))
        stamp = time.monotonic()
        intrinsics, scale = self.device.intrinsics, self._scale
        assert intrinsics is not None and scale is not None  # read_raw checked the stream
        depth = raw.astype(np.float32)
        depth *= scale
        return DepthFrame(depth, intrinsics, stamp)

    def close(self) -> None:
        """Stop the stream (safe to call twice)."""
        self.device.stop()

    def __enter__(self) -> Self:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.close()


def _fail(path: Path, what: str) -> DataFormatError:
    return DataFormatError(f"{path}: {what}")


def _load_metadata(path: Path) -> dict[str, Any]:
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise _fail(path, f"cannot be read ({exc.strerror})") from exc
    try:
        meta = json.loads(text)
    except json.JSONDecodeError as exc:
        raise _fail(path, f"is not valid JSON ({exc.msg} at line {exc.lineno})") from exc
    if not isinstance(meta, dict):
        raise _fail(path, f"must hold a JSON object; got {type(meta).__name__}")
    missing = [k for k in REQUIRED_KEYS if k not in meta]
    if missing:
        raise _fail(
            path,
            f"missing key(s) {', '.join(missing)}; camera.json must hold: "
            f"{', '.join(REQUIRED_KEYS)}",
        )
    return meta


def _parse_intrinsics(path: Path, value: Any) -> Intrinsics:
    if not isinstance(value, dict) or any(k not in value for k in _INTRINSIC_KEYS):
        raise _fail(
            path,
            f"'intrinsics' must be an object with keys {', '.join(_INTRINSIC_KEYS)}; got {value!r}",
        )
    try:
        return Intrinsics(*(value[k] for k in _INTRINSIC_KEYS))
    except (ConfigError, TypeError, ValueError) as exc:
        raise _fail(path, f"bad 'intrinsics': {exc}") from exc


def _parse_mount(path: Path, value: Any) -> Mount:
    if not isinstance(value, dict) or any(k not in value for k in _MOUNT_KEYS):
        raise _fail(
            path,
            "'mount' must be an object with keys link, pos (3 numbers, m) and quat (4 numbers, "
            f"w x y z); got {value!r}",
        )
    link = value["link"]
    if not isinstance(link, str) or not link:
        raise _fail(path, f"'mount' link must be a non-empty string; got {link!r}")
    try:
        return Mount(link, Pose(value["pos"], value["quat"]))
    except (ConfigError, TypeError, ValueError) as exc:
        raise _fail(path, f"bad 'mount' pose: {exc}") from exc


def _check_frame_file(path: Path, shape: tuple[int, int]) -> None:
    """Check a frame file's shape and type by memory-mapping it (no data read)."""
    expected = f"a float32 .npy array of shape {shape} (height, width), depth in m"
    if not path.is_file():
        raise _fail(path, f"missing; expected {expected}")
    try:
        array = np.load(path, mmap_mode="r", allow_pickle=False)
    except (OSError, ValueError) as exc:
        raise _fail(path, f"is not a .npy array ({exc}); expected {expected}") from exc
    got_shape, dtype = tuple(array.shape), array.dtype
    del array  # release the map
    if got_shape != shape or dtype != _DTYPE:
        raise _fail(path, f"holds a {dtype.name} array of shape {got_shape}; expected {expected}")


class ReplayCamera:
    """Depth frames of a recording (module docstring: the format), played back in order.

    The whole recording is checked when the camera is built (metadata, timestamps, every frame
    file's header), so a bad directory fails before anything moves; a frame's data is read when
    it is played.

    Args:
        directory: the recording, as written by :class:`DepthRecorder`.
        loop: after the last frame, start again from the first (timestamps keep increasing by
            the recording's span per lap); else :meth:`read` raises :class:`ReplayEndedError`.

    Attributes:
        camera_name: the recorded camera preset name.
        intrinsics: the frames' intrinsics.
        mount: the recorded camera-to-hand mount (MuJoCo camera frame in its link's frame).
        hand: the recorded hand's name, or ``None``.
        frame_count: frames in the recording.
        timestamps: each frame's recorded timestamp (s).

    Raises:
        ConfigError: ``directory`` does not exist or is not a directory.
        DataFormatError: a missing or malformed file (the message names it and what was
            expected).
    """

    def __init__(self, directory: str | os.PathLike[str], *, loop: bool = False) -> None:
        root = Path(directory)
        if not root.exists():
            raise ConfigError(f"replay directory {str(root)!r} does not exist; {_LAYOUT}")
        if not root.is_dir():
            raise ConfigError(f"replay path {str(root)!r} is not a directory; {_LAYOUT}")
        meta_path = root / CAMERA_FILE
        if not meta_path.is_file():
            raise _fail(meta_path, f"missing; {_LAYOUT}")
        meta = _load_metadata(meta_path)
        if meta["version"] != FORMAT_VERSION:
            raise _fail(
                meta_path, f"format version {meta['version']!r}; this reader reads version 1"
            )
        if meta["depth_units"] != "m" or meta["depth_dtype"] != "float32":
            raise _fail(
                meta_path,
                f"depth_units {meta['depth_units']!r} and depth_dtype {meta['depth_dtype']!r}; "
                "expected 'm' and 'float32'",
            )
        name = meta["camera"]
        if not isinstance(name, str) or not name:
            raise _fail(meta_path, f"'camera' must be a camera preset name; got {name!r}")
        count = meta["frame_count"]
        if isinstance(count, bool) or not isinstance(count, int) or count < 1:
            raise _fail(meta_path, f"'frame_count' must be an integer >= 1; got {count!r}")
        hand = meta.get("hand")
        self.directory = root
        self.loop = bool(loop)
        self.camera_name: str = name
        self.hand: str | None = hand if isinstance(hand, str) else None
        self.intrinsics = _parse_intrinsics(meta_path, meta["intrinsics"])
        self.mount = _parse_mount(meta_path, meta["mount"])
        self.frame_count = int(count)
        self.timestamps = self._load_timestamps(root / TIMESTAMPS_FILE)
        for index in range(self.frame_count):
            _check_frame_file(frame_path(root, index), self.intrinsics.shape)
        stamps = self.timestamps
        period = float(np.median(np.diff(stamps))) if len(stamps) > 1 else 0.0
        #: Time added to the timestamps per lap of a looped replay (s).
        self.lap_s = float(stamps[-1] - stamps[0]) + period
        self._next = 0
        self._started = False

    def _load_timestamps(self, path: Path) -> NDArray[np.float64]:
        expected = f"a float64 .npy array of shape ({self.frame_count},), non-decreasing s"
        if not path.is_file():
            raise _fail(path, f"missing; expected {expected}")
        try:
            stamps = np.load(path, allow_pickle=False)
        except (OSError, ValueError) as exc:
            raise _fail(path, f"is not a .npy array ({exc}); expected {expected}") from exc
        if stamps.shape != (self.frame_count,) or stamps.dtype != np.float64:
            raise _fail(
                path,
                f"holds a {stamps.dtype.name} array of shape {stamps.shape}; expected {expected}",
            )
        if not (np.all(np.isfinite(stamps)) and np.all(np.diff(stamps) >= 0.0)):
            raise _fail(path, f"holds non-finite or decreasing timestamps; expected {expected}")
        return np.asarray(stamps, dtype=np.float64)

    @property
    def position(self) -> int:
        """Frames read so far (over every lap)."""
        return self._next

    def start(self) -> Self:
        """Start from the first frame."""
        self._next = 0
        self._started = True
        return self

    def read(self, timeout_s: float = 1.0) -> DepthFrame:
        """The next recorded frame (returned at once; ``timeout_s`` is checked, not waited).

        Raises:
            HardwareError: not started.
            ReplayEndedError: every frame was played and ``loop`` is off.
            DataFormatError: the frame's data is not finite depths >= 0.
        """
        _timeout_ms(timeout_s)
        if not self._started:
            raise HardwareError("replay camera is not started; call start() first")
        lap, index = divmod(self._next, self.frame_count)
        if lap and not self.loop:
            raise ReplayEndedError(
                f"replay {str(self.directory)!r}: all {self.frame_count} frames played (give "
                "loop=True to start again from the first)"
            )
        path = frame_path(self.directory, index)
        try:
            depth = np.load(path, allow_pickle=False)
        except (OSError, ValueError) as exc:
            raise _fail(path, f"cannot be read ({exc})") from exc
        try:
            frame = DepthFrame(
                depth, self.intrinsics, float(self.timestamps[index]) + lap * self.lap_s
            )
        except ConfigError as exc:
            raise _fail(path, str(exc)) from exc
        self._next += 1
        return frame

    def close(self) -> None:
        """Stop the replay (safe to call twice)."""
        self._started = False

    def __enter__(self) -> Self:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.close()


class DepthRecorder:
    """Writes depth frames from any source into a recording (module docstring: the format).

    Frames go to disk as they are written; ``timestamps.npy`` and ``camera.json`` (last, so a
    directory with a ``camera.json`` is complete) when the recorder closes. Every frame must
    have the first frame's intrinsics.

    Args:
        directory: a new or empty directory (created with its parents).
        camera_name: the camera preset of the source.
        mount: the camera-to-hand mount (the hand spec's ``wrist_camera``, or a calibrated one).
        hand: the hand's name, stored for reference.

    Raises:
        ConfigError: ``directory`` is a file or a non-empty directory, or an empty camera name.
    """

    def __init__(
        self,
        directory: str | os.PathLike[str],
        *,
        camera_name: str,
        mount: Mount,
        hand: str | None = None,
    ) -> None:
        root = Path(directory)
        if root.exists() and (not root.is_dir() or any(root.iterdir())):
            raise ConfigError(
                f"recording directory {str(root)!r} must be new or empty; it "
                f"{'is a file' if not root.is_dir() else 'holds files'}"
            )
        if not isinstance(camera_name, str) or not camera_name:
            raise ConfigError(f"camera name must be a non-empty string; got {camera_name!r}")
        if not isinstance(mount, Mount):
            raise ConfigError(f"camera mount must be a Mount; got {type(mount)!r}")
        (root / FRAMES_DIR).mkdir(parents=True, exist_ok=True)
        self.directory = root
        self.camera_name = camera_name
        self.mount = mount
        self.hand = hand
        self.intrinsics: Intrinsics | None = None
        self._stamps: list[float] = []
        self._closed = False

    @property
    def frame_count(self) -> int:
        """Frames written so far."""
        return len(self._stamps)

    def write(self, frame: DepthFrame) -> None:
        """Append ``frame``.

        Raises:
            ConfigError: the recorder is closed, the frame's intrinsics differ from the first
                frame's, or its timestamp is earlier than the previous frame's.
        """
        if self._closed:
            raise ConfigError(f"recorder of {str(self.directory)!r} is closed; open a new one")
        if self._stamps and frame.timestamp < self._stamps[-1]:
            raise ConfigError(
                f"frame timestamps of a recording must not decrease; frame {self.frame_count} "
                f"has {frame.timestamp!r} s after {self._stamps[-1]!r} s"
            )
        if self.intrinsics is None:
            self.intrinsics = frame.intrinsics
        elif frame.intrinsics != self.intrinsics:
            raise ConfigError(
                f"every frame of a recording must have the first frame's intrinsics "
                f"{self.intrinsics}; frame {self.frame_count} has {frame.intrinsics}"
            )
        np.save(frame_path(self.directory, self.frame_count), frame.depth.astype(_DTYPE))
        self._stamps.append(frame.timestamp)

    def close(self) -> None:
        """Write the timestamps and ``camera.json`` (safe to call twice). A recorder that got
        no frame writes neither (and logs a warning): a recording holds at least one frame."""
        if self._closed:
            return
        self._closed = True
        if self.intrinsics is None:
            logger.warning("no frame recorded in %s; nothing written", self.directory)
            return
        np.save(self.directory / TIMESTAMPS_FILE, np.asarray(self._stamps, dtype=np.float64))
        k = self.intrinsics
        meta: dict[str, Any] = {
            "version": FORMAT_VERSION,
            "camera": self.camera_name,
            "intrinsics": {name: getattr(k, name) for name in _INTRINSIC_KEYS},
            "mount": {
                "link": self.mount.link,
                "pos": self.mount.pose.pos.tolist(),
                "quat": self.mount.pose.quat.tolist(),
            },
            "depth_units": "m",
            "depth_dtype": "float32",
            "frame_count": self.frame_count,
        }
        if self.hand is not None:
            meta["hand"] = self.hand
        # Written beside and renamed, so that camera.json is never half written.
        tmp = self.directory / f"{CAMERA_FILE}.tmp"
        tmp.write_text(json.dumps(meta, indent=2) + "\n", encoding="utf-8")
        tmp.replace(self.directory / CAMERA_FILE)
        logger.info("recorded %d depth frames in %s", self.frame_count, self.directory)

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


class CameraOption(NamedTuple):
    """A parsed ``--camera`` value: ``kind`` (``sim``, ``realsense``, ``replay``) and, for a
    replay, its directory."""

    kind: str
    directory: Path | None = None


def parse_camera_option(text: str) -> CameraOption:
    """Parse the bridge's ``--camera`` value: ``sim``, ``realsense`` or ``replay:DIR``.

    Raises:
        ConfigError: anything else, or ``replay:`` without a directory.
    """
    if text in ("sim", "realsense"):
        return CameraOption(text)
    if text.startswith("replay:"):
        directory = text[len("replay:") :]
        if not directory:
            raise ConfigError("camera 'replay:' needs a directory: replay:DIR")
        return CameraOption("replay", Path(directory))
    raise ConfigError(f"camera must be sim, realsense or replay:DIR; got {text!r}")


def open_depth_camera(option: CameraOption | str, *, loop: bool = False) -> DepthCamera:
    """The camera of a ``--camera`` value other than ``sim`` (the session renders that one on
    its own scene).

    Args:
        option: a :class:`CameraOption` or the option's text.
        loop: for a replay, loop at the end (see :class:`ReplayCamera`).

    Raises:
        ConfigError: ``sim``, or a bad option.
        MissingExtraError: ``realsense`` without ``pyrealsense2``.
        DataFormatError: a bad recording.
    """
    parsed = parse_camera_option(option) if isinstance(option, str) else option
    if parsed.kind == "realsense":
        return RealSenseDepthCamera()
    if parsed.kind == "replay" and parsed.directory is not None:
        return ReplayCamera(parsed.directory, loop=loop)
    raise ConfigError(
        f"camera {parsed.kind!r} has no device to open here; the bridge session renders the "
        "simulated camera on its own scene"
    )


def as_depth_frame(
    depth: ArrayLike, intrinsics: Intrinsics, timestamp: float | None = None
) -> DepthFrame:
    """A :class:`DepthFrame` of a depth image (m), stamped now (``time.monotonic()``) unless
    ``timestamp`` is given; for rendered images (``PerceptionPipeline.render_depth``)."""
    stamp = time.monotonic() if timestamp is None else timestamp
    return DepthFrame(np.asarray(depth, dtype=np.float32), intrinsics, stamp)
