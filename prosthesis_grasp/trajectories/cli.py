"""The ``prosthesis-grasp trajectories`` command (sample, plot) and object specs for it."""

from __future__ import annotations

import argparse
from pathlib import Path

import trimesh

from prosthesis_grasp.errors import ConfigError, MeshError, UnknownNameError

__all__ = ["PRIMITIVES", "register", "resolve_object_mesh"]

#: Primitive object specs and their parameters (all in m).
PRIMITIVES: dict[str, tuple[str, ...]] = {
    "box": ("x", "y", "z"),
    "cylinder": ("radius", "height"),
    "sphere": ("radius",),
}


def _parse_params(kind: str, text: str) -> dict[str, float]:
    params: dict[str, float] = {}
    for item in filter(None, (s.strip() for s in text.split(","))):
        key, sep, value = item.partition("=")
        key = key.strip()
        if not sep or key not in PRIMITIVES[kind]:
            raise ConfigError(
                f"{kind} parameter {item!r} is not of the form NAME=VALUE with NAME one of "
                f"{', '.join(PRIMITIVES[kind])}"
            )
        try:
            number = float(value)
        except ValueError:
            raise ConfigError(f"{kind} {key} must be a number in m; got {value!r}") from None
        if not 0.0 < number <= 2.0:
            raise ConfigError(f"{kind} {key} must lie in (0, 2] m; got {number!r} m")
        params[key] = number
    missing = [name for name in PRIMITIVES[kind] if name not in params]
    if missing:
        raise ConfigError(
            f"{kind} needs {', '.join(PRIMITIVES[kind])}; missing {', '.join(missing)} "
            f"(e.g. {kind}:" + ",".join(f"{n}=0.05" for n in PRIMITIVES[kind]) + ")"
        )
    return params


def resolve_object_mesh(spec: str, *, table_height: float = 0.0) -> trimesh.Trimesh:
    """Return the object of ``spec`` resting on the table, centred on the world z axis.

    ``spec`` is a primitive, ``cylinder:radius=R,height=H``, ``box:x=X,y=Y,z=Z`` or
    ``sphere:radius=R`` (m), or a path to a mesh file trimesh reads (STL, OBJ, PLY, ...; in m).
    The mesh is translated so that its bounding box is centred on x = y = 0 and its lowest
    point lies at ``z = table_height``; its orientation is kept (z up).

    Raises:
        UnknownNameError: the spec names no primitive and no file; the message lists both forms.
        ConfigError: a primitive's parameters are missing or out of range.
        MeshError: the file cannot be read as one triangle mesh.
    """
    kind, sep, rest = spec.partition(":")
    if sep and kind in PRIMITIVES:
        p = _parse_params(kind, rest)
        if kind == "cylinder":
            mesh = trimesh.creation.cylinder(radius=p["radius"], height=p["height"], sections=48)
        elif kind == "box":
            mesh = trimesh.creation.box(extents=(p["x"], p["y"], p["z"]))
        else:
            mesh = trimesh.creation.icosphere(subdivisions=3, radius=p["radius"])
    elif Path(spec).is_file():
        try:
            loaded = trimesh.load(spec, force="mesh")
        except Exception as exc:  # trimesh raises many types for bad files
            raise MeshError(f"cannot read mesh file {spec!r}: {exc}") from exc
        if not isinstance(loaded, trimesh.Trimesh) or len(loaded.faces) == 0:
            raise MeshError(f"mesh file {spec!r} holds no triangles")
        mesh = loaded
    else:
        raise UnknownNameError(
            f"no object {spec!r}; give a primitive ({', '.join(sorted(PRIMITIVES))}, e.g. "
            "cylinder:radius=0.033,height=0.12) or the path of a mesh file"
        )
    bounds = mesh.bounds
    mesh = mesh.copy()
    mesh.apply_translation(
        [
            -(bounds[0, 0] + bounds[1, 0]) / 2,
            -(bounds[0, 1] + bounds[1, 1]) / 2,
            table_height - bounds[0, 2],
        ]
    )
    return mesh


def _sample(args: argparse.Namespace) -> int:

    from prosthesis_grasp.trajectories.config import TrajectoryConfig
    from prosthesis_grasp.trajectories.generate import sample_trajectories
    from prosthesis_grasp.trajectories.io import save_trajectories

    values = {}
    if args.config is not None:
        import yaml

        try:
            values = yaml.safe_load(Path(args.config).read_text(encoding="utf-8")) or {}
        except (OSError, yaml.YAMLError) as exc:
            raise ConfigError(f"cannot read trajectory config {args.config!r}: {exc}") from exc
        if not isinstance(values, dict):
            raise ConfigError(f"trajectory config {args.config!r} must be a mapping")
    config = TrajectoryConfig.from_dict(values)
    mesh = resolve_object_mesh(args.object, table_height=args.table_height)
    trajectories = sample_trajectories(
        mesh, args.n, config, args.seed, table_height=args.table_height
    )
    meta = {
        "object": args.object,
        "seed": args.seed,
        "table_height": args.table_height,
        "config": config.to_dict(),
    }
    out = save_trajectories(args.out, trajectories, meta)
    durations = [t.metadata["approach_duration"] for t in trajectories]
    peaks = [t.metadata["peak_speed"] for t in trajectories]
    print(
        f"wrote {len(trajectories)} trajectories to {out} "
        f"(approach {min(durations):.2f}-{max(durations):.2f} s, "
        f"peak speed {min(peaks):.2f}-{max(peaks):.2f} m/s, "
        f"ray hits {sum(bool(t.metadata['ray_hit']) for t in trajectories)})"
    )
    if args.plot is not None:
        from prosthesis_grasp.trajectories.plot import plot_trajectories

        plot_trajectories(
            trajectories,
            args.plot,
            mesh=mesh,
            dome_radius=config.dome_radius[1],
            title=f"{len(trajectories)} approaches to {args.object}",
        )
        print(f"wrote {args.plot}")

    return 0


def _plot(args: argparse.Namespace) -> int:
    from prosthesis_grasp.trajectories.io import load_trajectories
    from prosthesis_grasp.trajectories.plot import plot_trajectories

    loaded = load_trajectories(args.path)
    items = list(loaded.trajectories)[: args.max]
    spec = args.object or loaded.metadata.get("object")
    table = loaded.metadata.get("table_height", 0.0)
    mesh = resolve_object_mesh(spec, table_height=table) if spec else None
    radius = loaded.metadata.get("config", {}).get("dome_radius", [None, None])[1]
    plot_trajectories(items, args.out, mesh=mesh, dome_radius=radius)
    print(f"wrote {args.out} ({len(items)} of {len(loaded)} trajectories)")
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``trajectories sample`` and ``trajectories plot`` to the ``prosthesis-grasp`` parser."""
    parser = subparsers.add_parser(
        "trajectories", help="sample, save and plot approach trajectories"
    )
    commands = parser.add_subparsers(dest="trajectories_command", required=True, metavar="ACTION")
    sample = commands.add_parser("sample", help="sample trajectories to an .npz file")
    sample.add_argument(
        "--object",
        required=True,
        help="cylinder:radius=R,height=H | box:x=X,y=Y,z=Z | sphere:radius=R (m) | mesh file",
    )
    sample.add_argument("-n", type=int, default=100, help="number of trajectories (default 100)")
    sample.add_argument("--out", required=True, type=Path, help="output .npz file")
    sample.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    sample.add_argument(
        "--table-height", type=float, default=0.0, help="table top z in m (default 0.0)"
    )
    sample.add_argument("--config", default=None, help="YAML file of TrajectoryConfig fields")
    sample.add_argument("--plot", type=Path, default=None, help="also write a 3-D plot (PNG)")
    sample.set_defaults(handler=_sample)
    plot = commands.add_parser("plot", help="3-D plot of trajectories from an .npz file")
    plot.add_argument("path", type=Path, help=".npz file written by `trajectories sample`")
    plot.add_argument("--out", required=True, type=Path, help="output image (PNG)")
    plot.add_argument("--object", default=None, help="object spec (default: the file's)")
    plot.add_argument("--max", type=int, default=50, help="most trajectories drawn (default 50)")
    plot.set_defaults(handler=_plot)
