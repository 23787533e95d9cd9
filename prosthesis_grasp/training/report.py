"""Report tables and plots: markdown tables, the learning curve, per-object success bars.

:func:`markdown_table` is the one table writer of the package's reports (evaluation,
robustness, the demo); the evaluation's JSON and CSV are written by
:func:`~prosthesis_grasp.training.evaluation.write_eval_outputs`.
"""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from prosthesis_grasp.errors import ConfigError, DataFormatError

__all__ = [
    "COMPARE_HEADER",
    "compare_markdown",
    "comparison_rows",
    "format_interval",
    "markdown_report",
    "markdown_table",
    "plot_learning_curve",
    "plot_per_object",
    "read_monitor_logs",
    "verdict_text",
    "wilson_interval",
]


def markdown_table(header: Sequence[str], rows: Iterable[Sequence[Any]]) -> list[str]:
    """Return the lines of a markdown table: the header, its rule, one line per row.

    Cells are written with ``str``; format numbers before.

    Raises:
        ConfigError: a row with another number of cells than the header.
    """
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for row in rows:
        cells = [str(cell) for cell in row]
        if len(cells) != len(header):
            raise ConfigError(
                f"a table row must have {len(header)} cells ({', '.join(header)}); got "
                f"{len(cells)}: {cells}"
            )
        lines.append("| " + " | ".join(cells) + " |")
    return lines


def wilson_interval(successes: int, episodes: int, z: float = 1.96) -> tuple[float, float]:
    """The Wilson score interval of a success rate (95 % for ``z`` 1.96), as fractions.

    Unlike the normal approximation it stays inside [0, 1] and is not empty at 0 or all
    successes, which matters for per-object rates over a handful of episodes.

    Raises:
        ConfigError: ``episodes`` below 1 or ``successes`` outside 0..episodes.
    """
    if episodes < 1 or not 0 <= successes <= episodes:
        raise ConfigError(
            f"a success rate needs 1 or more episodes and 0..episodes successes; got "
            f"{successes} of {episodes}"
        )
    rate = successes / episodes
    denominator = 1.0 + z * z / episodes
    centre = (rate + z * z / (2 * episodes)) / denominator
    half = z * math.sqrt(rate * (1 - rate) / episodes + z * z / (4 * episodes**2)) / denominator
    return max(0.0, centre - half), min(1.0, centre + half)


def _pct(value: float | None) -> str:
    return "n/a" if value is None else f"{100.0 * value:.1f} %"


def format_interval(bounds: Sequence[float], signed: bool = False) -> str:
    """``low-high %`` of an interval given as fractions (``[low, high]`` with a sign each when
    ``signed``, for a difference)."""
    low, high = (100.0 * float(b) for b in bounds)
    if signed:
        return f"[{low:+.1f}, {high:+.1f}] points"
    return f"{low:.1f}-{high:.1f} %"


def _rate_cells(success: Mapping[str, Any]) -> list[str]:
    """Cells: the pooled rate with its Wilson interval; the object mean with its bootstrap."""
    return [
        f"{_pct(success['rate'])} ({format_interval(success['wilson_95'])})",
        f"{_pct(success['object_mean'])} ({format_interval(success['object_mean_95'])})",
    ]


def _seconds(stats: Mapping[str, float | None]) -> str:
    if stats["mean"] is None:
        return "n/a"
    return f"{stats['mean']:.2f} +/- {stats['std']:.2f} s (median {stats['median']:.2f} s)"


def _visibility_lines(summary: Mapping[str, Any]) -> list[str]:
    """The section of success by the object's visible fraction (none for a summary without
    one, written before it existed)."""
    table = summary.get("by_visibility")
    if not table:
        return []
    return [
        "",
        "## By visible fraction",
        "",
        "How much of the object's projected area the wrist camera saw at its last looks before"
        " the grasp was triggered (`prosthesis_grasp.envs.visibility`); a bin holds fractions"
        ' from its low bound up to, not including, its high one, the last one 1.0 too; "not in'
        " view\": the object was not in the camera's image before the grasp (or not measured).",
        "",
        *markdown_table(
            ("visible fraction", "episodes", "success", "95 % CI"),
            [
                (
                    label,
                    row["episodes"],
                    _pct(row["success_rate"]),
                    "n/a" if row["wilson_95"] is None else format_interval(row["wilson_95"]),
                )
                for label, row in table.items()
            ],
        ),
    ]


def markdown_report(meta: Mapping[str, Any], summary: Mapping[str, Any]) -> str:
    """Return the markdown tables of one evaluation.

    Args:
        meta: what was evaluated (``policy``, ``split``, ``env_id``, ``env_kwargs``, seeds).
        summary: the output of :func:`~prosthesis_grasp.training.evaluation.summarize`.
    """
    success = summary["success"]
    protocol = meta.get("protocol", {})
    lines = [
        f"# Evaluation: {meta['policy']} on {meta['split']} objects",
        "",
        f"Env `{meta['env_id']}` with `{json.dumps(meta.get('env_kwargs', {}), sort_keys=True)}`;"
        f" evaluation protocol v{protocol.get('version', '?')}: {summary['episodes']} episodes,"
        f" {protocol.get('episodes_per_object', '?')} on each of {summary['objects']} objects"
        f" in {summary['seeds']} seed group(s) (base seed {meta['base_seed']}). Intervals are"
        " 95 %: Wilson for a rate, a bootstrap over objects for the mean of the per-object"
        " rates.",
        "",
        *markdown_table(
            (
                "policy",
                "split",
                "success (Wilson 95 %)",
                "object mean (bootstrap 95 %)",
                "per seed (mean +/- std)",
                "time to grasp",
                "episodes",
            ),
            [
                (
                    meta["policy"],
                    meta["split"],
                    *_rate_cells(success),
                    f"{_pct(success['mean'])} +/- {_pct(success['std'])}",
                    _seconds(summary["time_to_grasp"]),
                    summary["episodes"],
                )
            ],
        ),
        "",
        "## Outcomes",
        "",
        *markdown_table(
            ("outcome", "fraction"),
            [(name, _pct(frac)) for name, frac in summary["outcomes"].items()],
        ),
        *_visibility_lines(summary),
        "",
        "## Per category",
        "",
        *markdown_table(
            ("category", "episodes", "success", "95 % CI"),
            [
                (
                    name,
                    row["episodes"],
                    _pct(row["success_rate"]),
                    format_interval(row["wilson_95"]),
                )
                for name, row in summary["per_category"].items()
            ],
        ),
        "",
        "## Per object",
        "",
        *markdown_table(
            ("object", "category", "episodes", "success", "95 % CI"),
            [
                (
                    name,
                    row["category"],
                    row["episodes"],
                    _pct(row["success_rate"]),
                    format_interval(row["wilson_95"]),
                )
                for name, row in summary["per_object"].items()
            ],
        ),
    ]
    return "\n".join(lines) + "\n"


def verdict_text(labels: Sequence[str], comparison: Any) -> str:
    """One sentence: which agent is better on these episodes, or a tie when the interval of
    the difference contains 0."""
    a, b = labels
    diff = f"{100.0 * comparison.difference:+.1f} points"
    ci = format_interval(comparison.interval, signed=True)
    if comparison.verdict == "tie":
        return (
            f"verdict: tie ({a} - {b} = {diff}, 95 % interval {ci} contains 0; McNemar "
            f"p = {comparison.mcnemar_p:.3g})"
        )
    better, worse = (a, b) if comparison.verdict == "A" else (b, a)
    return (
        f"verdict: {better} better than {worse} ({a} - {b} = {diff}, 95 % interval {ci}; "
        f"McNemar p = {comparison.mcnemar_p:.3g})"
    )


def comparison_rows(labels: Sequence[str], split: str, comparison: Any) -> list[tuple[str, ...]]:
    """The row of :data:`COMPARE_HEADER` for one paired comparison."""
    a, b = labels
    return [
        (
            f"{a} - {b}",
            split,
            str(comparison.pairs),
            f"{100.0 * comparison.difference:+.1f} points",
            format_interval(comparison.interval, signed=True),
            f"{comparison.only_a} / {comparison.only_b}",
            f"{comparison.mcnemar_p:.3g}",
            format_interval(comparison.object_interval, signed=True),
            "tie" if comparison.verdict == "tie" else (a if comparison.verdict == "A" else b),
        )
    ]


#: Columns of a paired comparison's table.
COMPARE_HEADER = (
    "A - B",
    "split",
    "pairs",
    "difference",
    "95 % CI (Newcombe)",
    "discordant A / B",
    "McNemar p",
    "objects bootstrap 95 %",
    "better",
)


def compare_markdown(
    labels: Sequence[str],
    split: str,
    summaries: Sequence[Mapping[str, Any]],
    comparison: Any,
) -> str:
    """The paired table of two agents on the same episodes, and the verdict.

    Args:
        labels: the agents (A, B).
        split: the split they ran on.
        summaries: each agent's summary
            (:func:`~prosthesis_grasp.training.evaluation.summarize`).
        comparison: their :class:`~prosthesis_grasp.training.stats.PairedComparison`.
    """
    lines = [
        f"# Paired comparison: {labels[0]} against {labels[1]} on {split} objects",
        "",
        f"The same {comparison.pairs} episodes (reset seeds) for both agents. Difference: A's "
        "success rate minus B's, with Newcombe's (1998) method 10 interval for paired "
        "proportions; McNemar's exact test on the discordant episodes; the bootstrap over "
        "objects of the per-object differences beside it.",
        "",
        *markdown_table(
            ("agent", "split", "episodes", "success (Wilson 95 %)", "object mean (bootstrap 95 %)"),
            [
                (label, split, s["episodes"], *_rate_cells(s["success"]))
                for label, s in zip(labels, summaries, strict=True)
            ],
        ),
        "",
        *markdown_table(COMPARE_HEADER, comparison_rows(labels, split, comparison)),
        "",
        verdict_text(labels, comparison),
    ]
    return "\n".join(lines) + "\n"


def plot_per_object(summary: Mapping[str, Any], path: Path, title: str) -> Path:
    """Plot the success rate of each object (bars coloured by category); return ``path``."""
    import matplotlib.pyplot as plt

    per_object = summary["per_object"]
    names = list(per_object)
    rates = [100.0 * per_object[n]["success_rate"] for n in names]
    categories = sorted({per_object[n]["category"] for n in names})
    cmap = plt.get_cmap("tab10")
    colours = [cmap(categories.index(per_object[n]["category"]) % 10) for n in names]
    fig, ax = plt.subplots(figsize=(max(4.0, 0.45 * len(names) + 2.0), 3.6))
    ax.bar(range(len(names)), rates, color=colours)
    ax.set_xticks(range(len(names)), names, rotation=60, ha="right", fontsize=8)
    ax.set_ylim(0, 100)
    ax.set_ylabel("success (%)")
    ax.set_title(title, fontsize=10)
    handles = [plt.Rectangle((0, 0), 1, 1, color=cmap(i % 10)) for i in range(len(categories))]
    ax.legend(handles, categories, fontsize=7, loc="upper right")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def read_monitor_logs(monitor_dir: Path) -> dict[str, NDArray[np.float64]]:
    """Read every ``*.monitor.csv`` in ``monitor_dir`` into arrays ordered by wall time.

    Returns:
        ``timesteps`` (cumulative env steps at each episode's end, summed over envs),
        ``episode_return``, ``episode_length`` (steps), ``time`` (s since the start) and
        ``is_success`` (1.0 / 0.0, NaN where the log has no such column).

    Raises:
        DataFormatError: no log file, or a file is not a Monitor log.
    """
    files = sorted(Path(monitor_dir).glob("*.monitor.csv"))
    if not files:
        raise DataFormatError(f"no *.monitor.csv episode log in {str(monitor_dir)!r}")
    rows: list[tuple[float, float, float, float]] = []
    for file in files:
        with file.open(encoding="utf-8", newline="") as handle:
            header = handle.readline()
            if not header.startswith("#"):
                raise DataFormatError(f"{str(file)!r} is not a Monitor log (no '#' header line)")
            reader = csv.DictReader(handle)
            for row in reader:
                try:
                    success = row.get("is_success")
                    rows.append(
                        (
                            float(row["t"]),
                            float(row["r"]),
                            float(row["l"]),
                            float("nan") if success in (None, "") else float(success == "True"),
                        )
                    )
                except (KeyError, ValueError) as exc:
                    raise DataFormatError(f"bad row in {str(file)!r}: {row!r}") from exc
    data = np.array(sorted(rows), dtype=float).reshape(-1, 4)
    return {
        "time": data[:, 0],
        "episode_return": data[:, 1],
        "episode_length": data[:, 2],
        "timesteps": np.cumsum(data[:, 2]),
        "is_success": data[:, 3],
    }


def _rolling_mean(values: NDArray[np.float64], window: int) -> NDArray[np.float64]:
    if len(values) == 0:
        return values
    window = max(1, min(window, len(values)))
    kernel = np.ones(window) / window
    padded = np.concatenate([np.full(window - 1, values[0]), values])
    return np.convolve(padded, kernel, mode="valid")


def plot_learning_curve(monitor_dir: Path, path: Path, window: int = 50) -> Path:
    """Plot episode return and success rate (rolling means) against env steps; return ``path``.

    Raises:
        DataFormatError: the monitor logs cannot be read (see :func:`read_monitor_logs`).
    """
    import matplotlib.pyplot as plt

    logs = read_monitor_logs(monitor_dir)
    fig, (ax_r, ax_s) = plt.subplots(2, 1, figsize=(6.0, 5.0), sharex=True)
    steps = logs["timesteps"]
    ax_r.plot(steps, logs["episode_return"], ".", alpha=0.25, markersize=3)
    ax_r.plot(steps, _rolling_mean(logs["episode_return"], window), "-")
    ax_r.set_ylabel("episode return")
    success = logs["is_success"]
    if np.all(np.isfinite(success)):
        ax_s.plot(steps, 100.0 * _rolling_mean(success, window), "-")
    ax_s.set_ylim(0, 100)
    ax_s.set_ylabel(f"success (%, last {window} episodes)")
    ax_s.set_xlabel("env steps")
    fig.suptitle(f"learning curve ({len(steps)} episodes)", fontsize=10)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
