"""A virtual user who co-contracts to start, flexes to confirm, extends to open or cancel."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from prosthesis_grasp._checks import check_choice, check_positive, check_range
from prosthesis_grasp.emg.commands import AUTONOMY_MODES, Command, EpisodeEvent
from prosthesis_grasp.emg.signal import N_CHANNELS
from prosthesis_grasp.errors import ConfigError

__all__ = ["Contraction", "UserConfig", "VirtualUser"]


@dataclass(frozen=True)
class UserConfig:
    """How the virtual user reacts and contracts; figures marked "assumption" are choices.

    Attributes:
        autonomy: ``"confirm"`` (the user flexes to confirm the closing when the hand is near
            the goal) or ``"autonomous"`` (the user leaves the closing to the policy).
        reaction_median_s: median reaction time (s) from an episode event to the contraction
            onset, log-normal. Assumption: 0.3 s (simple visual reaction times are about
            0.2-0.25 s, Kosinski 2008, "A literature review on reaction time"; deciding to act
            adds to it).
        reaction_sigma: standard deviation of the log reaction time. Assumption: 0.25.
        level_median: median contraction level (fraction of MVC), log-normal. Assumption: 0.3.
        level_sigma: standard deviation of the log level (amplitude variability between
            contractions). Assumption: 0.2.
        duration_median_s: median contraction duration (s), log-normal. Assumption: 0.4 s.
        duration_sigma: standard deviation of the log duration. Assumption: 0.2.
        rise_s: activation rise time (s), raised cosine. Assumption: 0.03 s.
        fall_s: activation fall time (s), raised cosine. Assumption: 0.05 s.
        cocontraction_skew_s: standard deviation (s) of the extensor onset relative to the
            flexor onset in a co-contraction. Assumption: 0.01 s.
        cancel_probability: probability that the user cancels an engagement (extends) between
            initiation and the hand reaching the goal. Default 0.
    """

    autonomy: str = "confirm"
    reaction_median_s: float = 0.3
    reaction_sigma: float = 0.25
    level_median: float = 0.3
    level_sigma: float = 0.2
    duration_median_s: float = 0.4
    duration_sigma: float = 0.2
    rise_s: float = 0.03
    fall_s: float = 0.05
    cocontraction_skew_s: float = 0.01
    cancel_probability: float = 0.0

    def __post_init__(self) -> None:
        check_choice("autonomy mode", self.autonomy, AUTONOMY_MODES)
        check_range("median reaction time", self.reaction_median_s, 0.05, 2.0, unit="s")
        check_range("reaction time sigma", self.reaction_sigma, 0.0, 1.0)
        check_range("median contraction level", self.level_median, 0.01, 1.0, unit="of MVC")
        check_range("contraction level sigma", self.level_sigma, 0.0, 1.0)
        check_range("median contraction duration", self.duration_median_s, 0.05, 5.0, unit="s")
        check_range("contraction duration sigma", self.duration_sigma, 0.0, 1.0)
        check_positive("rise time", self.rise_s, unit="s")
        check_positive("fall time", self.fall_s, unit="s")
        check_range("co-contraction skew", self.cocontraction_skew_s, 0.0, 0.1, unit="s")
        check_range("cancel probability", self.cancel_probability, 0.0, 1.0)


@dataclass(frozen=True)
class Contraction:
    """One planned contraction of one muscle.

    Attributes:
        channel: 0 flexor, 1 extensor.
        onset_s: activation onset (s, trigger clock): the start of the rise.
        duration_s: time (s) from onset to the start of the fall.
        level: plateau activation (fraction of MVC).
        command: the command this contraction belongs to.
    """

    channel: int
    onset_s: float
    duration_s: float
    level: float
    command: Command


class VirtualUser:
    """Turns episode events into planned contractions and contractions into activations.

    Event -> command: ``APPROACH_STARTED`` -> co-contraction (initiate); ``NEAR_GOAL`` -> flexion
    (confirm; only in ``confirm`` mode); ``LIFT_DONE`` -> extension (release); ``GRASP_CLOSED``
    -> nothing. Each follows the event after a drawn reaction time.
    """

    def __init__(self, config: UserConfig | None = None, fs_hz: float = 2000.0) -> None:
        self.config = config if config is not None else UserConfig()
        self.fs_hz = check_positive("sampling rate", fs_hz, unit="Hz")
        self.contractions: list[Contraction] = []
        self.reset(np.random.default_rng(0))

    def reset(self, rng: np.random.Generator) -> None:
        """Forget every planned contraction; later draws come from ``rng``."""
        self._rng = rng
        self.contractions = []

    def _lognormal(self, median: float, sigma: float) -> float:
        return float(median * np.exp(sigma * self._rng.standard_normal()))

    def schedule(
        self,
        command: Command,
        onset_s: float,
        level: float | None = None,
        duration_s: float | None = None,
    ) -> list[Contraction]:
        """Plan the contractions of ``command`` starting at ``onset_s`` (s); return them.

        ``level`` (fraction of MVC) and ``duration_s`` (s) are drawn when not given.

        Raises:
            ConfigError: ``command`` is ``REST``, or a value is out of range.
        """
        cfg = self.config
        command = Command(command)
        if command is Command.REST:
            raise ConfigError("cannot schedule a REST contraction; use FLEX, EXTEND or COCONTRACT")
        check_range("contraction onset", onset_s, 0.0, 1e7, unit="s")
        if duration_s is None:
            duration_s = self._lognormal(cfg.duration_median_s, cfg.duration_sigma)
        check_positive("contraction duration", duration_s, unit="s")
        channels = {Command.FLEX: (0,), Command.EXTEND: (1,), Command.COCONTRACT: (0, 1)}[command]
        planned = []
        for ch in channels:
            lvl = level if level is not None else self._lognormal(cfg.level_median, cfg.level_sigma)
            lvl = check_range("contraction level", min(lvl, 1.0), 0.0, 1.0, unit="of MVC")
            skew = 0.0
            if command is Command.COCONTRACT and ch == 1 and cfg.cocontraction_skew_s > 0.0:
                skew = float(self._rng.normal(0.0, cfg.cocontraction_skew_s))
            planned.append(Contraction(ch, max(onset_s + skew, 0.0), duration_s, lvl, command))
        self.contractions.extend(planned)
        return planned

    def notify(self, event: EpisodeEvent, time_s: float) -> list[Contraction]:
        """React to an episode event reported at ``time_s`` (s); return the planned contractions."""
        cfg = self.config
        event = EpisodeEvent(event)
        rt = self._lognormal(cfg.reaction_median_s, cfg.reaction_sigma)
        if event is EpisodeEvent.APPROACH_STARTED:
            planned = self.schedule(Command.COCONTRACT, time_s + rt)
            if cfg.cancel_probability > 0.0 and self._rng.random() < cfg.cancel_probability:
                delay = float(self._rng.uniform(0.5, 1.5))
                planned += self.schedule(Command.EXTEND, planned[0].onset_s + delay)
            return planned
        if event is EpisodeEvent.NEAR_GOAL and cfg.autonomy == "confirm":
            return self.schedule(Command.FLEX, time_s + rt)
        if event is EpisodeEvent.LIFT_DONE:
            return self.schedule(Command.EXTEND, time_s + rt)
        return []

    def activation(self, start_sample: int, n: int) -> NDArray[np.float64]:
        """Activation (fraction of MVC) of samples ``start_sample .. start_sample + n - 1``.

        Returns:
            Array of shape ``(n, 2)`` in [0, 1]; overlapping contractions of a muscle add up
            (clipped at 1).
        """
        cfg = self.config
        out = np.zeros((n, N_CHANNELS))
        t0 = start_sample / self.fs_hz
        t1 = (start_sample + n) / self.fs_hz
        t = (start_sample + np.arange(n)) / self.fs_hz
        for c in self.contractions:
            end = c.onset_s + c.duration_s + cfg.fall_s
            if end <= t0 or c.onset_s >= t1:
                continue
            rise = np.clip((t - c.onset_s) / cfg.rise_s, 0.0, 1.0)
            fall = np.clip((end - t) / cfg.fall_s, 0.0, 1.0)
            shape = np.sin(0.5 * np.pi * np.minimum(rise, fall)) ** 2
            out[:, c.channel] += c.level * shape
        return np.minimum(out, 1.0)
