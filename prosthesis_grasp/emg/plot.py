"""Figure of a trigger trace: signals, envelopes, detector statistics with thresholds, states."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from prosthesis_grasp.emg.state_machine import TriggerState
from prosthesis_grasp.emg.trigger import TriggerTrace

__all__ = ["plot_trace"]

_NAMES = ("flexor", "extensor")


def plot_trace(trace: TriggerTrace, out: str | Path, title: str = "EMG trigger") -> Path:
    """Draw ``trace`` in four panels over time (s) and save it to ``out`` (PNG, PDF, ...).

    Panels: raw EMG (mV); normalised envelopes (fraction of MVC) with the envelope gate and the
    decoded commands; detector statistics (V^2, log scale) with their thresholds and the active
    stretches; the trigger state with every transition labelled.
    """
    import matplotlib.pyplot as plt

    t = trace.time_s
    fig, axes = plt.subplots(4, 1, figsize=(11, 9), sharex=True, constrained_layout=True)
    colors = ("tab:blue", "tab:orange")
    for c in range(2):
        axes[0].plot(t, 1e3 * trace.raw[:, c], lw=0.4, color=colors[c], label=_NAMES[c])
        axes[1].plot(t, trace.normalised[:, c], lw=1.0, color=colors[c], label=_NAMES[c])
        axes[2].semilogy(t, np.maximum(trace.statistic[:, c], 1e-16), lw=0.3, color=colors[c])
        axes[2].axhline(trace.threshold[c], color=colors[c], ls="--", lw=1.0)
        active = trace.detector_active[:, c]
        axes[2].fill_between(
            t,
            0,
            1,
            where=active,
            color=colors[c],
            alpha=0.15,
            transform=axes[2].get_xaxis_transform(),
        )
    axes[1].axhline(trace.level_on, color="k", ls=":", lw=1.0, label="envelope gate")
    for time_s, command in trace.commands:
        axes[1].axvline(time_s, color="tab:red", lw=0.8)
        axes[1].annotate(
            command.name.lower(),
            (time_s, 0.95),
            xycoords=("data", "axes fraction"),
            fontsize=8,
            rotation=90,
            va="top",
            ha="right",
            color="tab:red",
        )
    axes[3].step(t, trace.state, where="post", color="k")
    axes[3].set_yticks([s.value for s in TriggerState], [s.name.lower() for s in TriggerState])
    for e in trace.events:
        axes[3].annotate(
            e.cause,
            (e.time_s, e.target.value),
            fontsize=8,
            xytext=(3, 4),
            textcoords="offset points",
            color="tab:green",
        )
    axes[0].set_ylabel("raw EMG (mV)")
    axes[1].set_ylabel("envelope (MVC)")
    axes[2].set_ylim(bottom=1e-3 * float(np.min(trace.threshold)))
    axes[2].set_ylabel("statistic (V$^2$)\n-- threshold")
    axes[3].set_ylabel("trigger state")
    axes[3].set_xlabel("time (s)")
    axes[0].legend(loc="upper right", fontsize=8)
    axes[1].legend(loc="upper left", fontsize=8)
    axes[0].set_title(title)
    path = Path(out)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
