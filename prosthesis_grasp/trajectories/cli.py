"""The ``prosthesis-grasp trajectories`` command (sample, plot, import) and object specs for it."""

from __future__ import annotations

import argparse
import logging
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

import trimesh

from prosthesis_grasp.errors import ConfigError, DataFormatError, UnknownNameError

if TYPE_CHECKING:
    from prosthesis_grasp.objects.catalog import Catalog

__all__ = ["PRIMITIVES", "register", "resolve_object_mesh"]

logger = logging.getLogger(__name__)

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
        if not 0.0 < number < float("inf"):
            raise ConfigError(f"{kind} {key} must be a positive number of m; got {number!r} m")
        params[key] = number
    missing = [name for name in PRIMITIVES[kind] if name not in params]
    if missing:
        raise ConfigError(
            f"{kind} needs {', '.join(PRIMITIVES[kind])}; missing {', '.join(missing)} "
            f"(e.g. {kind}:" + ",".join(f"{n}=0.05" for n in PRIMITIVES[kind]) + ")"
        )
    return params


def _catalog_mesh(spec: str, catalog: Catalog | str | Path | None) -> trimesh.Trimesh | str:
    """The catalog object ``spec``'s visual mesh (m), or why there is none (for the message)."""
    from prosthesis_grasp.objects.catalog import Catalog

    try:
        if isinstance(catalog, Catalog):
            loaded = catalog
        else:
            loaded = Catalog.load(None if catalog is None else Path(catalog))
    except DataFormatError as exc:
        return f"a catalog object (the catalog cannot be read: {exc})"
    if spec in loaded.specs:
        return loaded.get(spec).load_mesh()
    names = ", ".join(loaded.names) if loaded.names else "none in this catalog"
    return f"a catalog object ({names})"


def resolve_object_mesh(
    spec: str,
    *,
    table_height: float = 0.0,
    catalog: Catalog | str | Path | None = None,
) -> trimesh.Trimesh:
    """Return the object of ``spec`` resting on the table, centred on the world z axis.

    ``spec`` is, tried in this order:

    - a primitive: ``cylinder:radius=R,height=H``, ``box:x=X,y=Y,z=Z`` or ``sphere:radius=R``
      (m);
    - the path of a mesh file (m), read and repaired as ``objects import`` does
      (:func:`~prosthesis_grasp.objects.mesh_import.read_mesh`: STL, OBJ, PLY, GLB, OFF);
    - the name of an object in the catalog (as ``objects show`` and ``bridge --object`` take).

    The mesh is translated so that its bounding box is centred on x = y = 0 and its lowest
    point lies at ``z = table_height``; its orientation is kept (z up). It is then checked as
    the sampler checks every object (:func:`~prosthesis_grasp.trajectories.poses.
    check_object_mesh`: finite, largest extent within the object library's bounds).

    Args:
        spec: the object, as above.
        table_height: table top z (m, world).
        catalog: the catalog for names: a loaded one, its folder, or None for the default
            (``Catalog.load()``: the shipped catalog and the user's imports); read only when
            ``spec`` is neither a primitive nor a file.

    Raises:
        UnknownNameError: the spec is no primitive, file or catalog name; the message lists
            the accepted forms and the catalog's names.
        ConfigError: a primitive's parameters are missing or not positive.
        MeshError: the file cannot be read as one triangle mesh, or the object is not finite
            or not of a hand-held size in m.
    """
    from prosthesis_grasp.trajectories.poses import check_object_mesh

    kind, sep, rest = spec.partition(":")
    if kind in PRIMITIVES and (sep or not Path(spec).is_file()):
        p = _parse_params(kind, rest)
        if kind == "cylinder":
            mesh = trimesh.creation.cylinder(radius=p["radius"], height=p["height"], sections=48)
        elif kind == "box":
            mesh = trimesh.creation.box(extents=(p["x"], p["y"], p["z"]))
        else:
            mesh = trimesh.creation.icosphere(subdivisions=3, radius=p["radius"])
    elif Path(spec).is_file():
        from prosthesis_grasp.objects.mesh_import import read_mesh

        mesh = read_mesh(Path(spec))
    else:
        found = _catalog_mesh(spec, catalog)
        if isinstance(found, str):
            from prosthesis_grasp.objects.mesh_import import SUPPORTED_SUFFIXES

            raise UnknownNameError(
                f"no object {spec!r}; give a primitive ({', '.join(sorted(PRIMITIVES))}, e.g. "
                f"cylinder:radius=0.033,height=0.12), {found} or the path of a mesh file "
                f"({', '.join(SUPPORTED_SUFFIXES)})"
            )
        mesh = found
    check_object_mesh(mesh, f"object {spec!r}")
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


def _read_config(path: str | None) -> dict[str, Any]:
    """The mapping of a YAML trajectory config file (empty without one)."""
    if path is None:
        return {}
    import yaml

    try:
        values = yaml.safe_load(Path(path).read_text(encoding="utf-8")) or {}
    except (OSError, UnicodeDecodeError, yaml.YAMLError) as exc:
        raise ConfigError(f"cannot read trajectory config {path!r}: {exc}") from exc
    if not isinstance(values, dict):
        raise ConfigError(
            f"trajectory config {path!r} must be a mapping of field names to values; "
            f"got {type(values).__name__}"
        )
    return values


def _positive(flag: str, value: int, what: str) -> int:
    if value < 1:
        raise ConfigError(f"{flag} must be a positive integer ({what}); got {value}")
    return value


def _sample(args: argparse.Namespace) -> int:
    from prosthesis_grasp.trajectories.config import TrajectoryConfig
    from prosthesis_grasp.trajectories.generate import sample_trajectories
    from prosthesis_grasp.trajectories.io import npz_path, save_trajectories
    from prosthesis_grasp.trajectories.plot import check_image_file

    n = _positive("-n", args.n, "trajectories to sample")
    # Every output is checked before the sampling, which can take minutes.
    out = npz_path(args.out)
    if args.plot is not None:
        check_image_file(args.plot)
    config = TrajectoryConfig.from_dict(_read_config(args.config))
    mesh = resolve_object_mesh(args.object, table_height=args.table_height, catalog=args.catalog)
    trajectories = sample_trajectories(
        mesh, n, config, args.seed, table_height=args.table_height, progress=sys.stderr.isatty()
    )
    meta = {
        "object": args.object,
        "seed": args.seed,
        "table_height": args.table_height,
        "config": config.to_dict(),
    }
    out = save_trajectories(out, trajectories, meta)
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
    from prosthesis_grasp.trajectories.plot import check_image_file, plot_trajectories

    most = _positive("--max", args.max, "most trajectories drawn")
    check_image_file(args.out)
    loaded = load_trajectories(args.path)
    items = list(loaded.trajectories)[:most]
    spec = args.object or loaded.metadata.get("object")
    table = loaded.metadata.get("table_height", 0.0)
    mesh = resolve_object_mesh(spec, table_height=table, catalog=args.catalog) if spec else None
    radius = loaded.metadata.get("config", {}).get("dome_radius", [None, None])[1]
    plot_trajectories(items, args.out, mesh=mesh, dome_radius=radius)
    print(f"wrote {args.out} ({len(items)} of {len(loaded)} trajectories)")
    return 0


def _import(args: argparse.Namespace) -> int:
    from prosthesis_grasp.trajectories.io import npz_path, save_trajectories
    from prosthesis_grasp.trajectories.replay import load_csv_trajectory

    out = npz_path(args.out)
    limits = {} if args.max_duration is None else {"max_duration": args.max_duration}
    trajectory = load_csv_trajectory(
        args.csv, control_rate=args.rate, time_unit=args.time_unit, **limits
    )
    out = save_trajectories(out, [trajectory], {"source": str(args.csv)})
    print(
        f"wrote {out} ({len(trajectory)} samples at {args.rate:g} Hz, "
        f"{trajectory.duration:.2f} s, from {trajectory.metadata['recorded_samples']} rows)"
    )
    return 0


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add ``trajectories sample``, ``plot`` and ``import`` to the ``prosthesis-grasp`` parser."""
    parser = subparsers.add_parser(
        "trajectories", help="sample, import, save and plot approach trajectories"
    )
    commands = parser.add_subparsers(dest="trajectories_command", required=True, metavar="ACTION")
    sample = commands.add_parser("sample", help="sample trajectories to an .npz file")
    sample.add_argument(
        "--object",
        required=True,
        help="cylinder:radius=R,height=H | box:x=X,y=Y,z=Z | sphere:radius=R (m) | mesh file "
        "(m) | catalog object name (see `objects list`)",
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
    for command in (sample, plot):
        command.add_argument(
            "--catalog",
            type=Path,
            default=None,
            help="catalog folder for object names, read alone (default: the shipped catalog and "
            "the user's imports, as `objects list` shows)",
        )
    imp = commands.add_parser(
        "import", help="resample a recorded trajectory (CSV: time,x,y,z,qw,qx,qy,qz) to .npz"
    )
    imp.add_argument("csv", type=Path, help="recorded hand-root poses, positions in m")
    imp.add_argument("--out", required=True, type=Path, help="output .npz file")
    imp.add_argument("--rate", type=float, default=20.0, help="control rate in Hz (default 20)")
    imp.add_argument(
        "--time-unit", default="s", help="unit of the time column: s, ms, us or ns (default s)"
    )
    imp.add_argument(
        "--max-duration",
        type=float,
        default=None,
        help="longest recording accepted, s (default 120: a reach lasts seconds)",
    )
    imp.set_defaults(handler=_import)
