"""The object catalog: ``objects/catalog.yaml``, its assets, splits, and atomic additions.

Layout of a catalog folder::

    catalog.yaml            version, objects (ObjectSpec entries), splits
    assets/<name>/visual.obj     visual mesh, object frame, m
    assets/<name>/collision.npz  convex collision hulls (hull_NNN vertex arrays, m)

:meth:`Catalog.add` is atomic: the assets are written into a temporary folder inside the
catalog, the object's scene is compiled, and only then is the folder renamed into ``assets/``
and ``catalog.yaml`` replaced (itself through a temporary file and ``os.replace``). On any error
nothing new remains in the catalog.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from prosthesis_grasp._checks import check_choice
from prosthesis_grasp.errors import ConfigError, DataFormatError
from prosthesis_grasp.objects.assets import ObjectAssets
from prosthesis_grasp.objects.spec import ObjectSpec
from prosthesis_grasp.objects.splits import SplitConfig, Splits, make_splits

__all__ = [
    "CATALOG_FILE",
    "CATALOG_VERSION",
    "DEFAULT_CATALOG_DIR",
    "Catalog",
    "generate_catalog",
]

CATALOG_FILE = "catalog.yaml"
CATALOG_VERSION = 1
#: The catalog shipped with the repository (``objects/`` at the repository root).
DEFAULT_CATALOG_DIR = Path(__file__).resolve().parents[2] / "objects"


@dataclass(frozen=True)
class Catalog:
    """A loaded catalog (read-only; :meth:`add` returns a new one).

    Attributes:
        root: the catalog folder.
        specs: objects by name, in catalog order.
        split_config: how the splits are drawn.
        splits: the seen/unseen lists.
    """

    root: Path
    specs: Mapping[str, ObjectSpec]
    split_config: SplitConfig
    splits: Splits

    @classmethod
    def load(cls, root: Path | None = None) -> Catalog:
        """Load ``catalog.yaml`` from ``root`` (default :data:`DEFAULT_CATALOG_DIR`).

        Raises:
            DataFormatError: the file is missing or malformed.
        """
        root = Path(root) if root is not None else DEFAULT_CATALOG_DIR
        path = root / CATALOG_FILE
        try:
            data = yaml.safe_load(path.read_text())
        except (OSError, yaml.YAMLError) as exc:
            raise DataFormatError(f"{path}: cannot read the catalog ({exc})") from exc
        if not isinstance(data, dict) or data.get("version") != CATALOG_VERSION:
            raise DataFormatError(
                f"{path}: expected a mapping with version {CATALOG_VERSION}; "
                f"got {type(data).__name__} with version "
                f"{data.get('version') if isinstance(data, dict) else None!r}"
            )
        try:
            specs = [ObjectSpec.from_dict(entry, root) for entry in data.get("objects") or []]
            config = SplitConfig.from_dict(data.get("split_config") or {})
        except (ConfigError, KeyError, TypeError) as exc:
            raise DataFormatError(f"{path}: bad entry ({exc})") from exc
        return cls._build(root, specs, config)

    @classmethod
    def empty(cls, root: Path, split_config: SplitConfig | None = None) -> Catalog:
        """Return an empty catalog at ``root`` and write its ``catalog.yaml``."""
        catalog = cls._build(Path(root), [], split_config or SplitConfig())
        Path(root).mkdir(parents=True, exist_ok=True)
        catalog._write_yaml()
        return catalog

    @classmethod
    def _build(cls, root: Path, specs: Sequence[ObjectSpec], config: SplitConfig) -> Catalog:
        by_name: dict[str, ObjectSpec] = {}
        for spec in specs:
            if spec.name in by_name:
                raise DataFormatError(f"{root / CATALOG_FILE}: object {spec.name!r} listed twice")
            by_name[spec.name] = spec
        splits = make_splits({n: s.category for n, s in by_name.items()}, config)
        return cls(root=root, specs=by_name, split_config=config, splits=splits)

    def __len__(self) -> int:
        return len(self.specs)

    def __iter__(self) -> Iterator[ObjectSpec]:
        return iter(self.specs.values())

    @property
    def names(self) -> list[str]:
        """Object names in catalog order."""
        return list(self.specs)

    @property
    def categories(self) -> list[str]:
        """Sorted categories present."""
        return sorted({s.category for s in self.specs.values()})

    def get(self, name: str) -> ObjectSpec:
        """Return the object called ``name``.

        Raises:
            UnknownNameError: no such object (the message lists those that exist).
        """
        check_choice("object", name, self.specs)
        return self.specs[name]

    def split(self, kind: str, part: str) -> list[ObjectSpec]:
        """Return the objects of one split.

        Args:
            kind: ``"instance"`` (held-out instances within each category) or ``"category"``
                (held-out categories).
            part: ``"seen"`` (train) or ``"unseen"`` (test).
        """
        check_choice("split kind", kind, ("instance", "category"))
        check_choice("split part", part, ("seen", "unseen"))
        names = self.splits.names(kind, part)
        return [self.specs[n] for n in names]

    def to_dict(self) -> dict[str, Any]:
        """Return the YAML document."""
        return {
            "version": CATALOG_VERSION,
            "split_config": self.split_config.to_dict(),
            "splits": self.splits.to_dict(),
            "objects": [spec.to_dict(self.root) for spec in self.specs.values()],
        }

    def _write_yaml(self) -> None:
        text = yaml.safe_dump(self.to_dict(), sort_keys=False, width=100)
        fd, tmp = tempfile.mkstemp(dir=self.root, prefix=".catalog-", suffix=".yaml.tmp")
        try:
            with os.fdopen(fd, "w") as handle:
                handle.write(text)
            os.replace(tmp, self.root / CATALOG_FILE)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise

    def add(self, assets: ObjectAssets, *, verify: bool = True) -> Catalog:
        """Write ``assets`` into the catalog atomically and return the new catalog.

        Args:
            assets: the object (from a generator, :func:`import_mesh` or the YCB loader).
            verify: compile the object's drop scene in MuJoCo before committing.

        Raises:
            ConfigError: an object of that name exists.
            MeshError, ModelError: the assets cannot be written or compiled (nothing is kept).
        """
        if assets.name in self.specs:
            raise ConfigError(
                f"object {assets.name!r} is already in the catalog {self.root}; choose another name"
            )
        final = self.root / "assets" / assets.name
        if final.exists():
            raise ConfigError(f"asset folder {final} exists but is not in the catalog; remove it")
        (self.root / "assets").mkdir(parents=True, exist_ok=True)
        staging = Path(tempfile.mkdtemp(dir=self.root, prefix=".import-"))
        moved = False
        try:
            staged = assets.write(staging)
            if verify:
                from prosthesis_grasp.objects.scene import compile_drop_scene

                compile_drop_scene(staged)
            spec = replace(
                staged,
                visual_mesh=final / staged.visual_mesh.name,
                collision_file=final / staged.collision_file.name,
            )
            new = self._build(self.root, [*self.specs.values(), spec], self.split_config)
            os.rename(staging, final)
            moved = True
            new._write_yaml()
            return new
        except BaseException:
            if moved:
                shutil.rmtree(final, ignore_errors=True)
            raise
        finally:
            shutil.rmtree(staging, ignore_errors=True)


def generate_catalog(
    root: Path,
    *,
    seed: int = 0,
    per_category: int = 4,
    categories: Sequence[str] | None = None,
    split_config: SplitConfig | None = None,
) -> Catalog:
    """Generate a catalog of procedural objects into an empty folder ``root``.

    Object ``<category>_<NN>`` draws from ``numpy.random.default_rng([seed, k, NN])`` where ``k``
    is the category's index in :data:`~prosthesis_grasp.objects.generators.PARAMETER_RANGES`, so
    the same seed gives the same catalog.

    Raises:
        ConfigError: ``root`` already holds a catalog, or ``per_category`` < 1.
        UnknownNameError: a category has no generator.
    """
    from prosthesis_grasp.objects.generators import PARAMETER_RANGES, generate

    root = Path(root)
    if (root / CATALOG_FILE).exists():
        raise ConfigError(f"{root / CATALOG_FILE} exists; generate into an empty folder")
    if per_category < 1:
        raise ConfigError(f"per_category must be at least 1; got {per_category!r}")
    known = list(PARAMETER_RANGES)
    chosen = list(categories) if categories is not None else known
    for category in chosen:
        check_choice("generator category", category, known)
    catalog = Catalog.empty(root, split_config)
    for category in chosen:
        for i in range(per_category):
            rng = np.random.default_rng([seed, known.index(category), i])
            assets = generate(category, rng, name=f"{category}_{i:02d}")
            source = dict(assets.source)
            source["seed"] = [seed, known.index(category), i]
            catalog = catalog.add(replace(assets, source=source), verify=False)
    return catalog
