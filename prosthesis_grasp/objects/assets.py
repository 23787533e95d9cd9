"""ObjectAssets: an object held in memory (meshes, hulls, physics) before it is written out."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import trimesh
from numpy.typing import NDArray

from prosthesis_grasp._checks import check_range
from prosthesis_grasp.errors import MeshError
from prosthesis_grasp.objects.geometry import mass_properties, metadata_of, write_hulls, write_obj
from prosthesis_grasp.objects.spec import MAX_MASS, ContactParams, ObjectSpec

__all__ = ["DEFAULT_FRICTION", "ObjectAssets"]

#: Default MuJoCo friction (sliding, torsional m, rolling m); see ``spec`` module docstring.
DEFAULT_FRICTION = (0.8, 0.005, 0.0001)


@dataclass(frozen=True)
class ObjectAssets:
    """An object's geometry and physics in memory (object frame, m, kg).

    Attributes:
        name: catalog name.
        category: object category.
        visual: visual mesh, object frame, m.
        hulls: convex collision pieces as vertex arrays, each (N >= 4, 3), m.
        spheres: sphere collision primitives, each (x, y, z, radius), m (balls use one: a
            polyhedral ball rocks on its facets and never comes to rest).
        mass: total mass (kg).
        friction: MuJoCo friction (sliding, torsional m, rolling m).
        contact: MuJoCo contact parameters.
        source: provenance written to the catalog.
    """

    name: str
    category: str
    visual: trimesh.Trimesh
    hulls: tuple[NDArray[np.float64], ...]
    mass: float
    friction: tuple[float, float, float] = DEFAULT_FRICTION
    contact: ContactParams = field(default_factory=ContactParams)
    source: Mapping[str, Any] = field(default_factory=dict)
    spheres: tuple[NDArray[np.float64], ...] = ()

    def __post_init__(self) -> None:
        check_range(f"mass of {self.name}", self.mass, 1e-3, MAX_MASS, unit="kg")
        if not self.hulls and not self.spheres:
            raise MeshError(f"object {self.name!r} has no collision piece (no hull, no sphere)")

    def write(self, folder: Path) -> ObjectSpec:
        """Write ``visual.obj`` and ``collision.npz`` into ``folder``; return the spec there."""
        folder.mkdir(parents=True, exist_ok=True)
        visual_path = folder / "visual.obj"
        collision_path = folder / "collision.npz"
        write_obj(self.visual, visual_path)
        write_hulls(self.hulls, collision_path, self.spheres)
        return self.to_spec(visual_path, collision_path)

    def to_spec(self, visual_path: Path, collision_path: Path) -> ObjectSpec:
        """Return the spec of these assets stored at the given paths (mass properties computed)."""
        props = mass_properties(self.visual, self.hulls, self.mass)
        metadata = metadata_of(self.visual, props.volume)
        source = dict(self.source)
        source["mass_properties"] = props.basis
        return ObjectSpec(
            name=self.name,
            category=self.category,
            visual_mesh=visual_path,
            collision_file=collision_path,
            mass=self.mass,
            friction=self.friction,
            com=tuple(float(v) for v in props.com),  # type: ignore[arg-type]
            inertia=tuple(float(v) for v in props.inertia),  # type: ignore[arg-type]
            metadata=metadata,
            contact=self.contact,
            source=source,
        )
