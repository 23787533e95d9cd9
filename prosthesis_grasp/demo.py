"""``prosthesis-grasp demo``: the main job on its embedded defaults (``make demo``).

For now it renders the Mia hand in each preset grasp, reached by simulation from open, and
prints each preset's closing time; the grasp pipeline (environment, policy, EMG trigger) will
replace it as the environment and the shipped policy land.
"""

from __future__ import annotations

import argparse
from pathlib import Path

__all__ = ["register", "run_demo"]


def run_demo(out: Path) -> list[Path]:
    """Write the demo's outputs into ``out``; return their paths."""
    from prosthesis_grasp.hands import mia_right
    from prosthesis_grasp.hands.measure import closing_time
    from prosthesis_grasp.hands.render import save_preset_grid

    spec = mia_right()
    picture = save_preset_grid(spec, out / "mia_presets.png")
    print(f"{'preset':12s} {'closing time (s)':>17s} {'from motor speeds (s)':>22s}")
    for preset in spec.presets:
        if preset == "open":
            continue
        measured, predicted = closing_time(spec, preset)
        print(f"{preset:12s} {measured:17.3f} {predicted:22.3f}")
    print(f"wrote {picture}")
    return [picture]


def _handler(args: argparse.Namespace) -> int:
    run_demo(args.out)
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``demo``."""
    parser = subparsers.add_parser("demo", help="run the main demo on its defaults")
    parser.add_argument("--out", type=Path, default=Path("runs/demo"), help="output folder")
    parser.set_defaults(handler=_handler)
