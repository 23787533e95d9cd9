"""Object library: ObjectSpec, procedural generators, mesh import, CoACD cache, catalog, splits."""

from __future__ import annotations

from prosthesis_grasp.objects.assets import DEFAULT_FRICTION, ObjectAssets
from prosthesis_grasp.objects.catalog import (
    SHIPPED_CATALOG_DIR,
    Catalog,
    generate_catalog,
    user_catalog_dir,
)
from prosthesis_grasp.objects.decompose import CoacdParams, Decomposition, decompose
from prosthesis_grasp.objects.generators import PARAMETER_RANGES, generate, generate_params
from prosthesis_grasp.objects.mesh_import import DEFAULT_DENSITY, import_mesh, read_mesh
from prosthesis_grasp.objects.scene import DropResult, drop_scene, render_grid, simulate_drop
from prosthesis_grasp.objects.spec import (
    DEFAULT_MAX_APERTURE,
    MAX_MASS,
    ContactParams,
    ObjectMetadata,
    ObjectSpec,
)
from prosthesis_grasp.objects.splits import SplitConfig, Splits, make_splits
from prosthesis_grasp.objects.ycb import YCB_MASSES, load_ycb, ycb_assets_from_folder

__all__ = [
    "DEFAULT_DENSITY",
    "DEFAULT_FRICTION",
    "DEFAULT_MAX_APERTURE",
    "MAX_MASS",
    "PARAMETER_RANGES",
    "SHIPPED_CATALOG_DIR",
    "YCB_MASSES",
    "Catalog",
    "CoacdParams",
    "ContactParams",
    "Decomposition",
    "DropResult",
    "ObjectAssets",
    "ObjectMetadata",
    "ObjectSpec",
    "SplitConfig",
    "Splits",
    "decompose",
    "drop_scene",
    "generate",
    "generate_catalog",
    "generate_params",
    "import_mesh",
    "load_ycb",
    "make_splits",
    "read_mesh",
    "render_grid",
    "simulate_drop",
    "user_catalog_dir",
    "ycb_assets_from_folder",
]
