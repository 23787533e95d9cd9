"""A scripted episode for the demo: initiate, approach, confirm (or not), hold, lift, release."""

from __future__ import annotations

import numpy as np

from prosthesis_grasp._checks import check_choice, check_range
from prosthesis_grasp.emg.commands import AUTONOMY_MODES, EpisodeEvent
from prosthesis_grasp.emg.signal import SignalConfig, noise_rms_for_snr
from prosthesis_grasp.emg.trigger import EmgTrigger, SimulatedSource, TriggerConfig, TriggerTrace
from prosthesis_grasp.emg.user import UserConfig

__all__ = ["DEMO_TIMELINE", "run_episode"]

#: (time s, event) the demo reports, standing in for the environment; ``grasp_closed`` follows
#: the closing permission after ``close_time_s``.
DEMO_TIMELINE: tuple[tuple[float, EpisodeEvent], ...] = (
    (0.5, EpisodeEvent.APPROACH_STARTED),
    (3.0, EpisodeEvent.NEAR_GOAL),
    (5.5, EpisodeEvent.LIFT_DONE),
)


def run_episode(
    mode: str = "confirm",
    seed: int = 0,
    snr: float = 20.0,
    duration_s: float = 8.0,
    step_s: float = 0.02,
    close_time_s: float = 0.4,
) -> tuple[EmgTrigger, TriggerTrace]:
    """Simulate one episode's EMG trigger at control steps of ``step_s`` (s).

    The environment is stood in for by :data:`DEMO_TIMELINE`; in ``autonomous`` mode the
    "policy" closes when the hand is near the goal. The grasp is reported closed
    ``close_time_s`` (s) after closing became allowed near the goal (Mia full closure about
    0.3-0.5 s, docs/MIA_HAND.md).

    Args:
        mode: ``"confirm"`` or ``"autonomous"``.
        seed: seed of every random draw (calibration and episode).
        snr: signal-to-noise ratio (dB) of a contraction at the user's median level.
        duration_s: episode length (s).
        step_s: control step (s), 0.02 s = 50 Hz.
        close_time_s: closing time (s) of the hand.

    Returns:
        The trigger (with its events) and the whole episode's trace.
    """
    check_choice("autonomy mode", mode, AUTONOMY_MODES)
    check_range("episode duration", duration_s, 1.0, 600.0, unit="s")
    check_range("control step", step_s, 0.001, 0.5, unit="s")
    user = UserConfig(autonomy=mode)
    base = SignalConfig()
    signal = SignalConfig(noise_rms_v=noise_rms_for_snr(snr, user.level_median, base.mvc_rms_v[0]))
    config = TriggerConfig.for_rate(signal.fs_hz, mode=mode)
    source = SimulatedSource(signal, user)
    rng = np.random.default_rng(seed)
    cal_rng, episode_rng = rng.spawn(2)
    trigger = EmgTrigger(config, source.calibrate(config, cal_rng), source)
    trigger.reset(episode_rng)
    pending = list(DEMO_TIMELINE)
    near_goal = False
    closing_since: float | None = None
    traces = []
    while trigger.time_s < duration_s - 1e-9:
        while pending and pending[0][0] <= trigger.time_s + 1e-9:
            event = pending.pop(0)[1]
            trigger.notify(event)
            near_goal = near_goal or event is EpisodeEvent.NEAR_GOAL
        traces.append(trigger.advance_traced(step_s))
        if near_goal and trigger.closing_allowed and trigger.state.name != "HOLDING":
            closing_since = trigger.time_s if closing_since is None else closing_since
            if trigger.time_s - closing_since >= close_time_s - 1e-9:
                trigger.notify(EpisodeEvent.GRASP_CLOSED)
        else:
            closing_since = None
    return trigger, TriggerTrace.concatenate(traces)
