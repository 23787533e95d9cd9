"""EMG trigger: signal model, causal processing, onset detection, state machine, replay.

Pure numpy/scipy (no MuJoCo, no torch), so the same code runs on a real device. Seed 004
chapter 4 (Figure 4.1): the user starts the autonomous module by co-contracting flexor and
extensor; the hand pre-shapes on the approach; the user confirms the closing with a flexion
(``confirm`` mode) or the policy closes by itself (``autonomous`` mode); an extension cancels
(before the grasp) or releases (after it) from any state.

Interface for the environment (one :class:`EmgTrigger` per environment, reset per episode)::

    config = TriggerConfig(mode="confirm")            # or TriggerConfig.for_rate(1000.0, ...)
    source = SimulatedSource(SignalConfig(), UserConfig(autonomy="confirm"))
    trigger = EmgTrigger(config, source.calibrate(config, rng_calibration), source)

    trigger.reset(rng)                                # per episode: time 0, IDLE, new draws
    trigger.notify(EpisodeEvent.APPROACH_STARTED)     # the virtual user reacts after a
    ...                                               # log-normal reaction time
    trigger.advance(control_dt)                       # each control step: pull and process
    if not trigger.closing_allowed:                   # mask the policy's closing commands
        action = mask_closing(action)
    if trigger.opening_requested:                     # cancel or release: open the hand
        action = open_hand(action)
    trigger.notify(EpisodeEvent.NEAR_GOAL)            # when the hand is within grasp range
    trigger.notify(EpisodeEvent.GRASP_CLOSED)         # when the grasp has closed
    trigger.notify(EpisodeEvent.LIFT_DONE)            # after the lift: the user releases
    info["emg"] = trigger.summary()                   # trigger times and latencies (s)
    outcome_cancelled = trigger.cancelled

``trigger.events`` lists every :class:`TriggerEvent` (time s, source, target, cause). On a real
device or a replay, call ``trigger.process(block)`` with raw ``(n, 2)`` blocks (V) instead of
``advance``. States: IDLE -> ENGAGED (co-contraction) -> CLOSING (flexion) -> HOLDING
(``GRASP_CLOSED``; from ENGAGED directly in autonomous mode) -> RELEASING (extension) -> IDLE
(after ``release_time_s``); an extension in ENGAGED or CLOSING cancels (-> RELEASING).
``closing_allowed`` is False in IDLE and RELEASING, and in ENGAGED unless the mode is
``autonomous``. Channels are always (flexor, extensor).
"""

from __future__ import annotations

from prosthesis_grasp.emg.calibration import Calibration, calibrate
from prosthesis_grasp.emg.commands import AUTONOMY_MODES, Command, EpisodeEvent
from prosthesis_grasp.emg.detection import (
    CommandClassifier,
    CommandConfig,
    CommandEvent,
    DetectorConfig,
    DoubleThresholdDetector,
    detector_statistic,
    tkeo,
)
from prosthesis_grasp.emg.processing import EmgProcessor, ProcessedBlock, ProcessingConfig
from prosthesis_grasp.emg.replay import (
    EmgRecording,
    EmgReplayError,
    RecordingSource,
    load_csv,
    load_ninapro_mat,
    resample,
    save_csv,
    save_ninapro_mat,
)
from prosthesis_grasp.emg.signal import (
    SignalConfig,
    SyntheticEmg,
    noise_rms_for_snr,
    snr_db,
    synthetic_calibration,
)
from prosthesis_grasp.emg.state_machine import TriggerEvent, TriggerState, TriggerStateMachine
from prosthesis_grasp.emg.trigger import (
    EmgSource,
    EmgTrigger,
    SimulatedSource,
    TriggerConfig,
    TriggerTrace,
)
from prosthesis_grasp.emg.user import Contraction, UserConfig, VirtualUser

__all__ = [
    "AUTONOMY_MODES",
    "Calibration",
    "Command",
    "CommandClassifier",
    "CommandConfig",
    "CommandEvent",
    "Contraction",
    "DetectorConfig",
    "DoubleThresholdDetector",
    "EmgProcessor",
    "EmgRecording",
    "EmgReplayError",
    "EmgSource",
    "EmgTrigger",
    "EpisodeEvent",
    "ProcessedBlock",
    "ProcessingConfig",
    "RecordingSource",
    "SignalConfig",
    "SimulatedSource",
    "SyntheticEmg",
    "TriggerConfig",
    "TriggerEvent",
    "TriggerState",
    "TriggerStateMachine",
    "TriggerTrace",
    "UserConfig",
    "VirtualUser",
    "calibrate",
    "detector_statistic",
    "load_csv",
    "load_ninapro_mat",
    "noise_rms_for_snr",
    "resample",
    "save_csv",
    "save_ninapro_mat",
    "snr_db",
    "synthetic_calibration",
    "tkeo",
]
