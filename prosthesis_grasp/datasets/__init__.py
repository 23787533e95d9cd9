"""Recorded demonstrations as Minari datasets (``prosthesis-grasp record``).

:func:`record_demonstrations` runs an agent (a scripted baseline or a policy) on the episodes of
an evaluation plan and writes every step as a `Minari <https://minari.farama.org>`_ dataset
(HDF5), which ``minari.load_dataset`` or plain ``h5py`` read without this library;
:func:`load_demonstrations` reads it back as numpy arrays per episode, for offline learners.
Needs the optional extra ``datasets`` (``pip install 'prosthesis_grasp[datasets]'``). The
format, and why Minari, are described in :mod:`prosthesis_grasp.datasets.record`.
"""

from __future__ import annotations

from prosthesis_grasp.datasets.record import (
    DATASET_NAMESPACE,
    EPISODE_METADATA_KEYS,
    FORMAT_VERSION,
    Demonstration,
    Demonstrations,
    EpisodeSpool,
    RecordResult,
    dataset_id_for,
    import_minari,
    load_demonstrations,
    record_demonstrations,
)

__all__ = [
    "DATASET_NAMESPACE",
    "EPISODE_METADATA_KEYS",
    "FORMAT_VERSION",
    "Demonstration",
    "Demonstrations",
    "EpisodeSpool",
    "RecordResult",
    "dataset_id_for",
    "import_minari",
    "load_demonstrations",
    "record_demonstrations",
]
