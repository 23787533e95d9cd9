"""Cost of one perception observation against the bare depth render, measured in one process.

Scene: a floor, a table, a 32-sided cylinder mesh object and a mocap "hand" of 12 geoms (visual
group 2 and collision group 3) carrying a D415-preset camera rendered at the default 64 x 48.
Prints the median time per call of each stage (render, observed cloud, imagined, fusion, whole
observation), the bare renders (``mujoco.Renderer`` depth render, ``mj_multiRay`` alone), the
ratio of the whole observation to the bare render, and how well the two backends agree.

Run: ``MUJOCO_GL=egl .venv/bin/python bench/perception.py``
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable

os.environ.setdefault("MUJOCO_GL", "egl")

import mujoco
import numpy as np
from dm_control import mjcf

from prosthesis_grasp.perception import (
    PerceptionConfig,
    PerceptionPipeline,
    add_camera,
    camera_mount_pose,
    camera_preset,
    fuse,
    intrinsics_from_model,
    make_depth_backend,
)
from prosthesis_grasp.transforms import quat_from_rpy

REPEATS = 300


def build_scene() -> tuple[mujoco.MjModel, list[str]]:
    root = mjcf.RootElement(model="bench")
    root.compiler.angle = "radian"
    root.worldbody.add("geom", type="plane", size=[2, 2, 0.1])
    root.worldbody.add("geom", type="box", size=[0.4, 0.3, 0.02], pos=[0.5, 0, 0.7])
    angles = np.linspace(0, 2 * np.pi, 32, endpoint=False)
    ring = np.column_stack([0.035 * np.cos(angles), 0.035 * np.sin(angles)])
    verts = np.vstack([np.c_[ring, np.zeros(32)], np.c_[ring, np.full(32, 0.12)]])
    root.asset.add("mesh", name="can", vertex=verts.ravel().tolist())
    obj = root.worldbody.add("body", name="object", pos=[0.5, 0.0, 0.72])
    obj.add("geom", type="mesh", mesh="can", group=2)
    obj.add("geom", type="cylinder", size=[0.035, 0.06], pos=[0, 0, 0.06], group=3)
    hand = root.worldbody.add("body", name="palm", mocap=True, pos=[0.1, 0.0, 0.95])
    hand.add("geom", type="box", size=[0.04, 0.02, 0.05], group=2, contype=0, conaffinity=0)
    hand.add("geom", type="box", size=[0.04, 0.02, 0.05], group=3, contype=0, conaffinity=0)
    links = ["palm"]
    for k in range(5):
        finger = hand.add("body", name=f"finger{k}", pos=[0.07, -0.03 + 0.015 * k, 0.0])
        finger.add(
            "geom",
            type="capsule",
            fromto=[0, 0, 0, 0.07, 0, 0],
            size=[0.007],
            group=2,
            contype=0,
            conaffinity=0,
        )
        finger.add(
            "geom",
            type="capsule",
            fromto=[0, 0, 0, 0.07, 0, 0],
            size=[0.007],
            group=3,
            contype=0,
            conaffinity=0,
        )
        links.append(f"finger{k}")
    spec = camera_preset("realsense_d415")
    mount = camera_mount_pose([0.0, 0.0, 0.07], forward=[1.0, 0.0, -0.5], up=[0.0, 0.0, 1.0])
    add_camera(hand, spec, mount, "wrist_camera")
    return mujoco.MjModel.from_xml_string(root.to_xml_string()), links


def per_call(fn: Callable[[], object], repeats: int = REPEATS) -> float:
    """Median over blocks of the time per call (ms)."""
    fn()
    blocks = []
    for _ in range(5):
        start = time.perf_counter()
        for _ in range(repeats // 5):
            fn()
        blocks.append((time.perf_counter() - start) / (repeats // 5))
    return float(np.median(blocks) * 1e3)


def main() -> None:
    model, links = build_scene()
    data = mujoco.MjData(model)
    data.mocap_quat[0] = quat_from_rpy([0.0, 0.3, 0.0])
    mujoco.mj_forward(model, data)
    spec = camera_preset("realsense_d415")
    k = intrinsics_from_model(model, "wrist_camera", spec.render_width, spec.render_height)
    print(f"render size {k.width} x {k.height} px, {model.ngeom} geoms, repeats {REPEATS}")

    renderer = mujoco.Renderer(model, k.height, k.width)
    renderer.enable_depth_rendering()
    out32 = np.empty(k.shape, np.float32)

    def bare_gl() -> None:
        renderer.update_scene(data, "wrist_camera")
        renderer.render(out=out32)

    ray = make_depth_backend("raycast", model, "wrist_camera", k, max_depth=spec.far)
    gl = make_depth_backend("gl", model, "wrist_camera", k, max_depth=spec.far)
    vec = ray._vec.reshape(-1)  # the backend's own buffers, for the bare call
    np.matmul(ray._rays_cam, data.cam_xmat[0].reshape(3, 3).T, out=ray._vec)
    geomid, dist = np.empty(k.width * k.height, np.int32), np.empty(k.width * k.height)

    def bare_ray() -> None:
        mujoco.mj_multiRay(
            model,
            data,
            data.cam_xpos[0],
            vec,
            ray.group_mask,
            1,
            -1,
            geomid,
            dist,
            None,
            dist.size,
            ray._cutoff,
        )

    t_bare_gl = per_call(bare_gl)
    t_bare_ray = per_call(bare_ray)
    d_ray, d_gl = ray.render(data).copy(), gl.render(data).copy()
    both = (d_ray > 0) | (d_gl > 0)
    agree = np.mean(np.abs(d_ray - d_gl)[both] < 2e-3) * 100.0
    print(f"bare GL depth render (mujoco.Renderer)     {t_bare_gl:7.3f} ms")
    print(f"bare mj_multiRay                            {t_bare_ray:7.3f} ms")
    print(f"backends agree within 2 mm on {agree:.2f} % of {both.sum()} hit pixels")

    for backend, bare in (("raycast", t_bare_ray), ("gl", t_bare_gl)):
        config = PerceptionConfig(
            camera=spec.with_render_size(k.width, k.height), backend=backend, table_height=0.72
        )
        pipe = PerceptionPipeline(model, "wrist_camera", config, hand_bodies=links)
        pipe.reset(0)
        rng = np.random.default_rng(0)
        depth_copy = pipe.render_depth(data).copy()
        t_render = per_call(lambda p=pipe: p.render_depth(data))
        t_obs = per_call(lambda p=pipe, d=depth_copy, r=rng: p.observed_points(data, d.copy(), r))
        t_img = per_call(lambda p=pipe: p.imagined_points(data))
        observed, filled = pipe.observed_points(data, depth_copy.copy(), rng)
        imagined = pipe.imagined_points(data)
        out = np.empty(pipe.obs_shape, np.float32)
        t_fuse = per_call(lambda o=observed, f=filled, i=imagined, b=out: fuse(o, f, i, out=b))
        t_total = per_call(lambda p=pipe, b=out: p.observe(model, data, out=b))
        print(f"\nbackend {backend}: (observed rows hold points: {int(filled.sum())})")
        print(f"  render (backend)        {t_render:7.3f} ms")
        print(f"  observed cloud          {t_obs:7.3f} ms  (noise, points, table, crop, sample)")
        print(f"  imagined cloud          {t_img:7.3f} ms")
        print(f"  fusion                  {t_fuse:7.3f} ms")
        print(f"  whole observation       {t_total:7.3f} ms")
        print(f"  ratio to bare GL render {t_total / t_bare_gl:7.2f} x")
        print(f"  ratio to bare {backend:8s}  {t_total / bare:7.2f} x")
        pipe.close()
    gl.close()
    renderer.close()


if __name__ == "__main__":
    main()
