"""``prosthesis-grasp hands``: list, describe, render and export the shipped hands."""

from __future__ import annotations

import argparse
from pathlib import Path

__all__ = ["register"]


def _list(args: argparse.Namespace) -> int:
    from prosthesis_grasp.hands import HANDS, get_hand

    for name in HANDS:
        spec = get_hand(name)
        print(
            f"{name:14s} {len(spec.motors)} motors ({', '.join(spec.motor_names)}), "
            f"{len(spec.joints)} joints, {spec.total_mass * 1000:.0f} g, "
            f"presets: {', '.join(spec.presets)}"
        )
    return 0


def _show(args: argparse.Namespace) -> int:
    from prosthesis_grasp.hands import get_hand

    spec = get_hand(args.name)
    print(f"{spec.name} ({spec.side} hand), mass {spec.total_mass * 1000:.1f} g")
    print("motors:")
    for m in spec.motors:
        print(
            f"  {m.name:8s} range [{m.range[0]:+.4f}, {m.range[1]:+.4f}] rad, "
            f"max speed {m.max_speed:.3f} rad/s, {m.units_per_rad:.2f} units/rad"
        )
    print("couplings:")
    for c in spec.couplings:
        law = f"{c.gain:g} * {'|q|' if c.absolute else 'q'} {c.offset:+g}"
        clip = f" clipped to [{c.clip[0]:.4f}, {c.clip[1]:.4f}]" if c.clip else ""
        print(f"  {c.joint:14s} <- {c.motor:6s} {c.mechanism:5s} {law}{clip}")
    print("presets (motor targets, rad):")
    for name, targets in spec.presets.items():
        print(f"  {name:12s} " + ", ".join(f"{k}={v:+.2f}" for k, v in targets.items()))
    return 0


def _render(args: argparse.Namespace) -> int:
    from prosthesis_grasp.hands import get_hand
    from prosthesis_grasp.hands.render import save_preset_grid

    print(save_preset_grid(get_hand(args.hand), args.out))
    return 0


def _export(args: argparse.Namespace) -> int:
    from prosthesis_grasp.hands.export import export_mia_folder

    for path in export_mia_folder(args.folder):
        print(path)
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``hands list | show NAME | render | export``."""
    parser = subparsers.add_parser("hands", help="the shipped hand models")
    sub = parser.add_subparsers(dest="hands_command", required=True, metavar="ACTION")
    sub.add_parser("list", help="list the shipped hands").set_defaults(handler=_list)
    show = sub.add_parser("show", help="motors, couplings and presets of a hand")
    show.add_argument("name")
    show.set_defaults(handler=_show)
    render = sub.add_parser("render", help="render the presets to a PNG grid")
    render.add_argument("--hand", default="mia_right")
    render.add_argument("--out", type=Path, default=Path("runs/presets.png"))
    render.set_defaults(handler=_render)
    export = sub.add_parser("export", help="write the Menagerie-style Mia model folder")
    export.add_argument("folder", type=Path, nargs="?", default=Path("models/mia_hand"))
    export.set_defaults(handler=_export)
