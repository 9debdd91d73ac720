"""Capsules fitted to the collision meshes of the Panda and the UR5: every vertex (read here
with numpy, not with the library's reader) is inside its capsule, and the capsule is not much
larger than the mesh's bounding box. Also the FMU's distance output against the exact
distance of those capsules placed on pinocchio's link frames."""

from __future__ import annotations

import json

import numpy as np
import pytest

from corobot.cosim import Instance
from corobot.geometry import Capsule, body10_capsules, min_capsule_distance
from helpers import set_reals
from urdf_truth import (
    PANDA,
    UR5,
    Pinocchio,
    collision_meshes,
    point_segment_distance,
    stl_vertices,
    urdf_dump,
)


def naive_capsule_volume(extent: np.ndarray) -> float:
    """Volume of the obvious capsule around a box of edges `extent`: along its longest edge with
    the half diagonal of the cross-section as radius, or the sphere of the half diagonal."""
    e1, e2, e3 = sorted(extent, reverse=True)
    r = 0.5 * np.hypot(e2, e3)
    along = np.pi * r * r * (e1 + 4.0 / 3.0 * r)
    sphere = 4.0 / 3.0 * np.pi * (0.5 * np.linalg.norm(extent)) ** 3
    return min(along, sphere)


def fitted(urdf_fmu_dir, case) -> list[dict]:
    return json.loads((urdf_fmu_dir / f"{case.name}_capsules.json").read_text())["capsules"]


@pytest.mark.parametrize("case", [PANDA, UR5], ids=lambda c: c.name)
def test_fitted_capsules_hold_every_mesh_vertex(urdf_fmu_dir, case):
    capsules = fitted(urdf_fmu_dir, case)
    meshes = collision_meshes(case)
    mesh_capsules = [c for c in capsules if any(link == c["link"] for link, _, _ in meshes)]
    assert len(mesh_capsules) == len([m for m in meshes if m[0] in {c["link"] for c in capsules}])
    ratios = {}
    for (link, origin, file), capsule in zip(
        [m for m in meshes if m[0] in {c["link"] for c in capsules}], mesh_capsules, strict=True
    ):
        assert capsule["link"] == link
        local = stl_vertices(file)
        vertices = local @ origin[:3, :3].T + origin[:3, 3]
        distance = point_segment_distance(
            vertices, np.array(capsule["p1"]), np.array(capsule["p2"])
        )
        assert distance.max() <= capsule["radius"], (
            f"{link}: a vertex {distance.max() - capsule['radius']:.2e} m outside"
        )
        extent = local.max(axis=0) - local.min(axis=0)
        length = np.linalg.norm(np.subtract(capsule["p2"], capsule["p1"]))
        r = capsule["radius"]
        volume = np.pi * r * r * (length + 4.0 / 3.0 * r)
        ratios[link] = volume / np.prod(extent)
        # Tight: some vertex lies on the surface (within 0.1 mm), and the capsule is smaller
        # than the obvious one around the mesh's bounding box.
        assert distance.max() >= r - 1e-4
        assert volume <= naive_capsule_volume(extent), link
    print("volume ratio to bounding box:", {k: round(float(v), 2) for k, v in ratios.items()})


def capsules_on_pinocchio_frames(
    truth: Pinocchio, capsules: list[dict], q: np.ndarray
) -> list[Capsule]:
    """The capsule file's capsules placed with pinocchio's link frames."""
    placed = []
    for c in capsules:
        pose = truth.link_pose(q, c["link"])
        rot, origin = pose[:3, :3], pose[:3, 3]
        a, b = rot @ np.asarray(c["p1"]) + origin, rot @ np.asarray(c["p2"]) + origin
        placed.append(Capsule(a, b, c["radius"]))
    return placed


@pytest.mark.parametrize("case", [PANDA, UR5], ids=lambda c: c.name)
def test_fmu_distance_is_the_exact_distance_on_pinocchio_frames(urdf_fmu_dir, case):
    capsules = fitted(urdf_fmu_dir, case)
    truth = Pinocchio(case, urdf_dump(case, [], [])["joints"])
    controller = Instance("ssa", urdf_fmu_dir / f"SafetyController_{case.name}.fmu")
    # One minimum distance for every pair, so the critical pair is the closest one.
    controller.initialize(0.0, {"dmin": 0.25, **{f"human[{i}].dmin": 0.25 for i in range(1, 11)}})
    rng = np.random.default_rng(7)
    worst = 0.0
    try:
        for _ in range(25):
            q = rng.uniform(truth.model.lowerPositionLimit, truth.model.upperPositionLimit)
            offset = rng.uniform([0.3, -0.8], [1.2, 0.8])
            human = body10_capsules(tuple(offset))
            values = {f"q[{j + 1}]": q[j] for j in range(len(q))}
            values.update({f"dq[{j + 1}]": 0.0 for j in range(len(q))})
            values.update({f"u_ref[{j + 1}]": 0.0 for j in range(len(q))})
            for i, cap in enumerate(human, start=1):
                for k in range(3):
                    values.update(
                        {
                            f"human[{i}].a[{k + 1}]": cap.a[k],
                            f"human[{i}].b[{k + 1}]": cap.b[k],
                            f"human[{i}].va[{k + 1}]": 0.0,
                            f"human[{i}].vb[{k + 1}]": 0.0,
                        }
                    )
            set_reals(controller, values)
            controller.read_outputs()
            expected = min_capsule_distance(
                capsules_on_pinocchio_frames(truth, capsules, q), human
            )[0]
            worst = max(worst, abs(controller.get("d") - expected))
    finally:
        controller.free()
    print(f"max |d - exact distance on pinocchio frames| = {worst:.2e} m")
    assert worst <= 1e-9
