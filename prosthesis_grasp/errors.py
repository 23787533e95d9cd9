"""The library's one exception hierarchy.

Every error the library raises on purpose derives from :class:`ProsthesisGraspError`. A message
says what was wrong, the value given and what is accepted (names that exist, ranges), so that a
user can fix the call from the message alone.

Children also derive from the matching built-in (``ValueError``, ``KeyError``, ``OSError``) so that
code written against the standard library keeps working.
"""

from __future__ import annotations

__all__ = [
    "ClusterError",
    "ConfigError",
    "DataFormatError",
    "HardwareError",
    "MeshError",
    "MissingExtraError",
    "ModelError",
    "ObservationMismatchError",
    "ProsthesisGraspError",
    "ProtocolError",
    "SafetyError",
    "UnknownNameError",
]


class ProsthesisGraspError(Exception):
    """Base class of every error raised on purpose by ``prosthesis_grasp``."""


class ConfigError(ProsthesisGraspError, ValueError):
    """An argument or configuration value is out of range, of the wrong shape, or not finite."""


class ObservationMismatchError(ConfigError):
    """An observation breaks the policy's observation contract (a key missing or extra, a shape
    or dtype other than the contract's, label columns that are not its one-hot layout).

    Attributes:
        key: the observation key at fault (``None`` when the observation is not a dict).
        expected: what the contract takes there.
        got: what came.
    """

    def __init__(
        self, message: str, *, key: str | None = None, expected: object = None, got: object = None
    ) -> None:
        super().__init__(message)
        self.key = key
        self.expected = expected
        self.got = got


class UnknownNameError(ProsthesisGraspError, KeyError):
    """A name (preset, motor, object, camera, env id, ...) does not exist; the message lists those
    that do."""

    def __str__(self) -> str:
        # KeyError quotes its argument; a sentence reads better unquoted.
        return str(self.args[0]) if self.args else ""


class ModelError(ProsthesisGraspError):
    """A model cannot be built or loaded: a hand, object or scene model, or a trained policy
    (its model file or its normalisation statistics)."""


class MeshError(ProsthesisGraspError, ValueError):
    """A mesh file cannot be read, repaired or used (names the file and the problem)."""


class DataFormatError(ProsthesisGraspError, ValueError):
    """A recorded file (trajectory, EMG, point cloud) is malformed; names the file and the fault."""


class HardwareError(ProsthesisGraspError, OSError):
    """A device or transport failed (port closed, timeout, no reply)."""


class ProtocolError(ProsthesisGraspError, ValueError):
    """A frame or line on a hardware protocol is malformed (wrong length, unknown id, out of
    range)."""


class SafetyError(ProsthesisGraspError):
    """A safety limit was hit and the requested action was refused."""


class MissingExtraError(ProsthesisGraspError, ImportError):
    """An optional dependency is not installed; the message names the extra to install."""


class ClusterError(ProsthesisGraspError, ConnectionError):
    """A compute cluster (Ray) cannot be reached, lacks the resources asked for, or lost a
    worker; names the address and what to check."""
