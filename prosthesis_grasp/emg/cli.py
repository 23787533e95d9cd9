"""The ``prosthesis-grasp emg`` command: ``demo`` (simulated episode plot) and ``replay FILE``."""

from __future__ import annotations

import argparse

from prosthesis_grasp.errors import ConfigError

__all__ = ["register"]


def _parse_span(text: str) -> tuple[float, float]:
    try:
        a, b = (float(v) for v in text.split(":"))
    except ValueError as exc:
        raise argparse.ArgumentTypeError(f"expected START:END in s; got {text!r}") from exc
    if not 0.0 <= a < b:
        raise argparse.ArgumentTypeError(f"expected 0 <= START < END (s); got {text!r}")
    return (a, b)


def _column_index(option: str, text: str | None, default: int) -> int:
    """A .mat column given on the command line: a 0-based index of the ``emg`` field."""
    if text is None:
        return default
    try:
        return int(text)
    except ValueError:
        raise ConfigError(
            f"{option} of a .mat file must be a 0-based column index of its 'emg' field (an "
            f"integer, default {default}); got {text!r}"
        ) from None


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``emg`` command with its ``demo`` and ``replay`` sub-commands."""
    emg = subparsers.add_parser("emg", help="EMG trigger: simulated demo, replay of recordings")
    sub = emg.add_subparsers(dest="emg_command", required=True, metavar="SUBCOMMAND")
    demo = sub.add_parser("demo", help="simulate an episode and plot signals, detection, states")
    demo.add_argument("--out", default="emg.png", help="figure path (default emg.png)")
    demo.add_argument("--mode", choices=("confirm", "autonomous"), default="confirm")
    demo.add_argument("--seed", type=int, default=0)
    demo.add_argument("--snr-db", type=float, default=20.0, help="SNR (dB) at the median level")
    demo.add_argument("--duration", type=float, default=8.0, help="episode length (s)")
    demo.set_defaults(handler=_demo)
    rep = sub.add_parser("replay", help="run the trigger on a recorded CSV or Ninapro .mat file")
    rep.add_argument("file", help="CSV (time, flexor, extensor) or .mat with an 'emg' field")
    rep.add_argument("--mode", choices=("confirm", "autonomous"), default="confirm")
    rep.add_argument("--fs", type=float, default=None, help=".mat rate (Hz) if no 'frequency'")
    rep.add_argument("--flexor", default=None, help="flexor column (CSV name or .mat index)")
    rep.add_argument("--extensor", default=None, help="extensor column (CSV name or .mat index)")
    rep.add_argument("--scale", type=float, default=1.0, help="file unit to V (1e-3 for mV)")
    rep.add_argument("--rate", type=float, default=2000.0, help="trigger rate (Hz), resampled")
    rep.add_argument("--rest", type=_parse_span, default=(0.0, 2.0), help="rest span START:END s")
    rep.add_argument("--mvc", type=_parse_span, default=None, help="MVC span (default: all)")
    rep.add_argument("--out", default=None, help="optional figure path")
    rep.set_defaults(handler=_replay)


def _demo(args: argparse.Namespace) -> int:
    from prosthesis_grasp.emg.demo import run_episode
    from prosthesis_grasp.emg.plot import plot_trace

    trigger, trace = run_episode(args.mode, args.seed, args.snr_db, args.duration)
    path = plot_trace(trace, args.out, f"EMG trigger demo ({args.mode}, {args.snr_db:g} dB SNR)")
    for e in trigger.events:
        print(
            f"{e.time_s:8.3f} s  {e.source.name.lower():>9} -> {e.target.name.lower():<9} {e.cause}"
        )
    print(f"wrote {path}")
    return 0


def _replay(args: argparse.Namespace) -> int:
    from pathlib import Path

    from prosthesis_grasp.emg.calibration import calibrate
    from prosthesis_grasp.emg.replay import (
        NINAPRO_EXTENSOR,
        NINAPRO_FLEXOR,
        check_rest_span,
        load_csv,
        load_ninapro_mat,
        resample,
        span_slice,
    )
    from prosthesis_grasp.emg.trigger import EmgTrigger, TriggerConfig

    path = Path(args.file)
    if path.suffix.lower() == ".mat":
        flexor = _column_index("--flexor", args.flexor, NINAPRO_FLEXOR)
        extensor = _column_index("--extensor", args.extensor, NINAPRO_EXTENSOR)
        rec = load_ninapro_mat(path, args.fs, flexor, extensor, args.scale)
    else:
        names = None
        if args.flexor is not None or args.extensor is not None:
            if args.flexor is None or args.extensor is None:
                raise ConfigError(
                    f"a CSV channel mapping names both columns; got --flexor {args.flexor!r} "
                    f"and --extensor {args.extensor!r} (omit both for a file with exactly the "
                    f"two channel columns after time)"
                )
            names = (str(args.flexor), str(args.extensor))
        rec = load_csv(path, names, args.scale)
    rec = resample(rec, args.rate)
    config = TriggerConfig.for_rate(rec.fs_hz, mode=args.mode)
    rest = rec.samples[check_rest_span(rec, args.rest, config.processing)]
    mvc = rec.samples if args.mvc is None else rec.samples[span_slice(rec, args.mvc, "MVC")]
    calibration = calibrate(rest, mvc, config.processing, config.detector)
    trigger = EmgTrigger(config, calibration)
    trace = trigger.process_traced(rec.samples)
    print(f"{path}: {rec.duration_s:.3f} s at {rec.fs_hz:g} Hz, {len(trace.commands)} commands")
    for t, command in trace.commands:
        print(f"{t:8.3f} s  command {command.name.lower()}")
    for e in trigger.events:
        print(
            f"{e.time_s:8.3f} s  {e.source.name.lower():>9} -> {e.target.name.lower():<9} {e.cause}"
        )
    if args.out:
        from prosthesis_grasp.emg.plot import plot_trace

        print(f"wrote {plot_trace(trace, args.out, f'EMG replay: {path.name}')}")
    return 0
