"""The ``prosthesis-grasp record`` command: an agent's episodes as a Minari dataset."""

from __future__ import annotations

import argparse
import contextlib
import logging
import os
from pathlib import Path

from prosthesis_grasp.training.cli import add_scenario_options

__all__ = ["register"]

#: Default worker processes, as ``eval``'s: two, or one on a one-core machine.
DEFAULT_WORKERS = min(2, os.cpu_count() or 1)


def _names(text: str) -> list[str]:
    return [v.strip() for v in text.split(",") if v.strip()]


def _record(args: argparse.Namespace) -> int:
    from prosthesis_grasp._logging import log_to_stderr
    from prosthesis_grasp.datasets.record import record_demonstrations

    verbose = log_to_stderr(logging.INFO) if args.verbose else contextlib.nullcontext()
    with verbose:
        result = record_demonstrations(
            args.out,
            args.agent,
            args.episodes,
            split=args.split,
            split_kind=args.split_kind,
            approach=args.approach,
            task=args.task,
            handover=args.handover,
            objects=args.objects,
            workers=args.workers,
            base_seed=args.seed,
            overwrite=args.overwrite,
        )
    successes = sum(r.is_success for r in result.records)
    print(
        f"recorded {len(result.records)} episodes ({result.steps} steps, {successes} successes) "
        f"in {result.wall_time_s:.1f} s: Minari dataset {result.dataset_id!r} in {result.out}"
    )
    print(
        f"load it with MINARI_DATASETS_PATH={result.out} and "
        f"minari.load_dataset({result.dataset_id!r}), with h5py from "
        f"{result.data_path / 'main_data.hdf5'}, or with "
        f"prosthesis_grasp.datasets.load_demonstrations({str(result.out)!r})"
    )
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``record``."""
    record = subparsers.add_parser(
        "record",
        help="record an agent's episodes as a Minari dataset (demonstrations)",
        description="Run an agent on the episodes of an evaluation plan (those `eval` runs with "
        "the same arguments) and write every step as a Minari dataset (HDF5) under --out. "
        "Needs the extra 'datasets'.",
    )
    record.add_argument(
        "--agent",
        required=True,
        help="close_at_goal, rule_based (scripted baselines), shipped, or a policy run "
        "directory or model .zip",
    )
    record.add_argument(
        "--episodes",
        type=int,
        required=True,
        help="target episodes, rounded up to a whole number per object as eval's (--objects "
        "for fewer objects)",
    )
    record.add_argument(
        "--out", type=Path, required=True, help="new or empty folder: the datasets root"
    )
    record.add_argument("--split", default="seen", help="seen or unseen objects (default seen)")
    record.add_argument("--split-kind", default=None, help="instance or category split")
    add_scenario_options(record)
    record.add_argument(
        "--objects",
        type=_names,
        default=None,
        help="comma-separated objects of the split (default: all of them)",
    )
    record.add_argument(
        "--workers",
        type=int,
        default=DEFAULT_WORKERS,
        help=f"worker processes running the episodes (default {DEFAULT_WORKERS})",
    )
    record.add_argument("--seed", type=int, default=0, help="base seed of the plan (eval's)")
    record.add_argument(
        "--overwrite", action="store_true", help="replace a dataset recorded in --out before"
    )
    record.add_argument("--verbose", action="store_true", help="log each episode on stderr")
    record.set_defaults(handler=_record)
