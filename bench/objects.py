"""Benchmark of the object library: scene compile time per object, CoACD cached vs uncached.

Run: ``.venv/bin/python bench/objects.py``. Ratios are against baselines measured in the same
process (the machine is shared and noisy): compile time against a one-box scene, the cached
decomposition against the uncached one.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import mujoco
import numpy as np
import trimesh

from prosthesis_grasp.objects.catalog import Catalog
from prosthesis_grasp.objects.decompose import CoacdParams, decompose
from prosthesis_grasp.objects.generators import generate
from prosthesis_grasp.objects.scene import compile_drop_scene

BOX_XML = """<mujoco><worldbody><geom type="plane" size="1 1 .1"/>
<body pos="0 0 .1"><freejoint/><geom type="box" size=".02 .02 .02"/></body></worldbody></mujoco>"""


def _best(fn, repeats: int = 3) -> float:  # type: ignore[no-untyped-def]
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return min(times)


def main() -> None:
    """Print the figures."""
    catalog = Catalog.load()
    baseline = _best(lambda: mujoco.MjModel.from_xml_string(BOX_XML))
    print(f"baseline one-box scene compile: {1e3 * baseline:.2f} ms")
    print(f"{'object':<14} {'pieces':>6} {'compile ms':>10} {'x baseline':>10}")
    totals = []
    for spec in catalog:
        t = _best(lambda spec=spec: compile_drop_scene(spec))
        totals.append(t)
        pieces = len(spec.load_hulls()) + len(spec.load_spheres())
        print(f"{spec.name:<14} {pieces:>6} {1e3 * t:>10.2f} {t / baseline:>10.1f}")
    print(f"mean compile {1e3 * np.mean(totals):.2f} ms over {len(totals)} objects")

    mug = generate("mug", np.random.default_rng(0)).visual
    a = trimesh.creation.box(extents=[0.06, 0.02, 0.02]).apply_translation([0.03, 0.01, 0.01])
    b = trimesh.creation.box(extents=[0.02, 0.06, 0.02]).apply_translation([0.01, 0.03, 0.01])
    bracket = trimesh.boolean.union([a, b], engine="manifold")
    params = CoacdParams()
    with tempfile.TemporaryDirectory() as cache:
        for label, mesh in (("L bracket", bracket), ("mug", mug)):
            start = time.perf_counter()
            first = decompose(mesh, params, cache_dir=Path(cache))
            uncached = time.perf_counter() - start
            start = time.perf_counter()
            second = decompose(mesh, params, cache_dir=Path(cache))
            cached = time.perf_counter() - start
            assert not first.cache_hit and second.cache_hit
            print(
                f"CoACD {label} ({len(mesh.faces)} faces -> {len(first.hulls)} hulls): "
                f"uncached {uncached:.3f} s, cached {1e3 * cached:.2f} ms, "
                f"speed-up x{uncached / cached:.0f}"
            )


if __name__ == "__main__":
    main()
