"""The URDF robots of PyPI `example-robot-data` and their truth from pinocchio (PyPI `pin`):
where the files are, how to run the library's `urdf_dump`, and pinocchio's answers."""

from __future__ import annotations

import importlib.metadata
import json
import os
import subprocess
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin

from conftest import REPO_ROOT

#: The example-robot-data share directory: `package://example-robot-data/...` resolves here.
SHARE = Path(
    str(
        importlib.metadata.distribution("example-robot-data").locate_file(
            "cmeel.prefix/share/example-robot-data"
        )
    )
)
TARGET = Path(os.environ.get("CARGO_TARGET_DIR", REPO_ROOT / "target"))


@dataclass(frozen=True)
class UrdfCase:
    """A URDF of example-robot-data and the chain the tests take from it."""

    name: str
    urdf: Path
    tip: str

    def options(self, *extra: str) -> list[str]:
        """Command-line options of package_fmus / urdf_dump for this robot."""
        return [
            "--urdf",
            str(self.urdf),
            "--tip-link",
            self.tip,
            "--package-path",
            f"example-robot-data={SHARE}",
            *extra,
        ]


PANDA = UrdfCase("panda", SHARE / "robots/panda_description/urdf/panda.urdf", "panda_hand")
UR5 = UrdfCase("ur5", SHARE / "robots/ur_description/urdf/ur5_robot.urdf", "ee_link")


def release_binary(name: str) -> Path:
    """A binary of the release build (scripts/test.sh builds them before pytest)."""
    path = TARGET / "release" / name
    assert path.is_file(), f"{path} is missing: run cargo build --release"
    return path


def urdf_dump(case: UrdfCase, states: list[dict], points: list[list[float]], *extra: str) -> dict:
    """The library's kinematics and dynamics of `case` at `states` (see src/bin/urdf_dump.rs)."""
    request = json.dumps({"states": states, "points": points})
    run = subprocess.run(
        [str(release_binary("urdf_dump")), *case.options(*extra)],
        input=request,
        capture_output=True,
        text=True,
        check=False,
    )
    assert run.returncode == 0, run.stderr
    return json.loads(run.stdout)


class Pinocchio:
    """pinocchio's model of the same chain: joints off it locked at their neutral position."""

    def __init__(self, case: UrdfCase, chain_joints: list[str]):
        full = pin.buildModelFromUrdf(str(case.urdf))
        keep = {full.getJointId(j) for j in chain_joints}
        locked = [i for i in range(1, full.njoints) if i not in keep]
        self.model = pin.buildReducedModel(full, locked, pin.neutral(full)) if locked else full
        self.data = self.model.createData()
        assert [self.model.names[i] for i in range(1, self.model.njoints)] == chain_joints

    def link_pose(self, q: np.ndarray, link: str) -> np.ndarray:
        """World pose (4x4) of a URDF link frame."""
        pin.framesForwardKinematics(self.model, self.data, q)
        return self.data.oMf[self.model.getFrameId(link)].homogeneous

    def point_jacobian(self, q: np.ndarray, link: str, local: np.ndarray) -> np.ndarray:
        """3 x n Jacobian of the point at `local` in the link frame: J_v - [p - o]x J_w."""
        frame = self.model.getFrameId(link)
        pin.computeJointJacobians(self.model, self.data, q)
        pin.framesForwardKinematics(self.model, self.data, q)
        jac = pin.getFrameJacobian(self.model, self.data, frame, pin.LOCAL_WORLD_ALIGNED)
        pose = self.data.oMf[frame]
        r = pose.rotation @ local
        skew = np.array([[0, -r[2], r[1]], [r[2], 0, -r[0]], [-r[1], r[0], 0]])
        return jac[:3] - skew @ jac[3:]

    def mass_matrix(self, q: np.ndarray) -> np.ndarray:
        """M(q) (pinocchio fills the upper triangle)."""
        m = pin.crba(self.model, self.data, q)
        return np.triu(m) + np.triu(m, 1).T

    def bias_forces(self, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
        """N(q, dq) = C(q, dq) dq + g(q)."""
        return pin.nonLinearEffects(self.model, self.data, q, dq)


#: The robots of the acceleration-input FMUs: `panda` and `ur5`, with fitted capsules.
ACCELERATION_ROBOTS = (PANDA.options(), UR5.options())
#: The torque-input Panda, packaged as `panda_torque` (with the disk human, as every torque
#: robot is).
PANDA_TORQUE = PANDA.options("--input", "torque", "--name", "panda_torque")


def package_urdf_fmus(out: Path, robots=ACCELERATION_ROBOTS) -> str:
    """Package, into `out`, the built-in FMUs and the URDF robots `robots` (each the
    command-line options of one `--urdf`, e.g. `PANDA.options("--input", "torque")`);
    returns what package_fmus printed."""
    run = subprocess.run(
        [
            str(release_binary("package_fmus")),
            "--out",
            str(out),
            "--lib",
            str(TARGET / "release" / "libcorobot_safety.so"),
            *(option for robot in robots for option in robot),
        ],
        capture_output=True,
        text=True,
        check=False,
    )
    assert run.returncode == 0, run.stderr
    return run.stdout


def braking_limits(options: list[str]) -> dict:
    """The speed limits the safety controller of the robot of `options` enforces and the
    deceleration it counts on (urdf_dump's `braking`)."""
    request = json.dumps({"states": [], "braking": True})
    run = subprocess.run(
        [str(release_binary("urdf_dump")), *options],
        input=request,
        capture_output=True,
        text=True,
        check=False,
    )
    assert run.returncode == 0, run.stderr
    return json.loads(run.stdout)["braking"]


def collision_meshes(case: UrdfCase) -> list[tuple[str, np.ndarray, Path]]:
    """(link, 4x4 collision origin in the link frame, STL file) of every mesh collision element."""
    import xml.etree.ElementTree as ET

    meshes = []
    for link in ET.parse(case.urdf).getroot().iter("link"):
        for collision in link.iter("collision"):
            mesh = collision.find("geometry/mesh")
            if mesh is None:
                continue
            origin = collision.find("origin")
            xyz = [
                float(v)
                for v in (origin.get("xyz", "0 0 0") if origin is not None else "0 0 0").split()
            ]
            rpy = [
                float(v)
                for v in (origin.get("rpy", "0 0 0") if origin is not None else "0 0 0").split()
            ]
            pose = pin.SE3(pin.rpy.rpyToMatrix(*rpy), np.array(xyz)).homogeneous
            file = SHARE / mesh.get("filename").removeprefix("package://example-robot-data/")
            meshes.append((link.get("name"), pose, file))
    return meshes


def stl_vertices(path: Path) -> np.ndarray:
    """Vertices (k x 3) of a binary STL file, read with numpy."""
    data = path.read_bytes()
    count = int(np.frombuffer(data, dtype="<u4", count=1, offset=80)[0])
    record = np.dtype([("normal", "<f4", 3), ("v", "<f4", (3, 3)), ("attr", "<u2")])
    facets = np.frombuffer(data, dtype=record, count=count, offset=84)
    return facets["v"].reshape(-1, 3).astype(float)


def point_segment_distance(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distances of the points `p` (k x 3) from the segment a-b."""
    ab = b - a
    length2 = float(ab @ ab)
    t = np.zeros(len(p)) if length2 == 0.0 else np.clip((p - a) @ ab / length2, 0.0, 1.0)
    return np.linalg.norm(p - (a + t[:, None] * ab), axis=1)
