"""Kinematics and dynamics of URDF robots that no one here wrote (the UR5 and Franka Panda of
example-robot-data) against pinocchio: every link frame, point Jacobians, M(q) and N(q, dq)
with gravity, at random states within the joint limits, to 1e-9."""

from __future__ import annotations

import numpy as np
import pytest

from urdf_truth import PANDA, TARGET, UR5, Pinocchio, release_binary, urdf_dump

TOLERANCE = 1e-9
POINTS = [[0.0, 0.0, 0.0], [0.12, -0.05, 0.07], [-0.3, 0.2, 0.1]]


def random_states(model, count: int, seed: int) -> list[dict]:
    """States with q uniform within the limits and dq uniform within the speed limits."""
    rng = np.random.default_rng(seed)
    lo, hi = model.lowerPositionLimit, model.upperPositionLimit
    return [
        {
            "q": list(rng.uniform(lo, hi)),
            "dq": list(rng.uniform(-1, 1, model.nv) * model.velocityLimit),
        }
        for _ in range(count)
    ]


@pytest.fixture(scope="module", params=[PANDA, UR5], ids=lambda c: c.name)
def compared(request):
    """(case, pinocchio, states, the library's answers) for 12 random states."""
    case = request.param
    joints = urdf_dump(case, [], [])["joints"]
    truth = Pinocchio(case, joints)
    states = random_states(truth.model, 12, seed=len(case.name))
    return case, truth, states, urdf_dump(case, states, POINTS, "--input", "torque")


def test_every_link_frame_matches(compared):
    _, truth, states, ours = compared
    worst = 0.0
    for state, answer in zip(states, ours["states"], strict=True):
        for link, frame in zip(ours["links"], answer["frames"], strict=True):
            expected = truth.link_pose(np.array(state["q"]), link)
            worst = max(worst, np.abs(np.reshape(frame, (4, 4)) - expected).max())
    print(f"max link-frame error {worst:.2e}")
    assert worst <= TOLERANCE
    assert len(ours["links"]) >= truth.model.njoints


def test_point_jacobians_match(compared):
    _, truth, states, ours = compared
    worst = 0.0
    for state, answer in zip(states, ours["states"], strict=True):
        q = np.array(state["q"])
        for link, jacobians in zip(ours["links"], answer["jacobians"], strict=True):
            for point, jacobian in zip(POINTS, jacobians, strict=True):
                expected = truth.point_jacobian(q, link, np.array(point))
                worst = max(worst, np.abs(np.reshape(jacobian, expected.shape) - expected).max())
    print(f"max point-Jacobian error {worst:.2e}")
    assert worst <= TOLERANCE


def test_mass_matrix_matches(compared):
    _, truth, states, ours = compared
    n = truth.model.nv
    worst = max(
        np.abs(np.reshape(a["mass_matrix"], (n, n)) - truth.mass_matrix(np.array(s["q"]))).max()
        for s, a in zip(states, ours["states"], strict=True)
    )
    print(f"max M error {worst:.2e}")
    assert worst <= TOLERANCE


def test_bias_forces_with_gravity_match(compared):
    _, truth, states, ours = compared
    worst = max(
        np.abs(
            np.array(a["bias_forces"]) - truth.bias_forces(np.array(s["q"]), np.array(s["dq"]))
        ).max()
        for s, a in zip(states, ours["states"], strict=True)
    )
    print(f"max N error {worst:.2e}")
    assert worst <= TOLERANCE
    # Gravity is in: at rest N is not zero for either arm.
    rest = truth.bias_forces(np.array(states[0]["q"]), np.zeros(truth.model.nv))
    assert np.abs(rest).max() > 1.0


@pytest.mark.xfail(
    strict=True,
    reason="known defect: the torque-input Panda's SafetyController is refused at packaging, "
    "since the sampled braking bound finds its effort limits unable to brake against the bias "
    "forces at the speed limit (issue 8's torque deceleration bound against issue 10's Panda)",
)
def test_torque_plant_of_the_panda_integrates_pinocchios_forward_dynamics(tmp_path):
    """ArmPlant_panda_torque over 0.2 s under constant torques against RK4 (the plant's 1 ms
    steps) of pinocchio's articulated-body forward dynamics, gravity included."""
    import subprocess

    import pinocchio as pin

    urdf_fmu_dir = tmp_path
    run = subprocess.run(
        [
            str(release_binary("package_fmus")),
            "--out",
            str(tmp_path),
            "--lib",
            str(TARGET / "release" / "libcorobot_safety.so"),
            *PANDA.options("--input", "torque", "--name", "panda_torque"),
        ],
        capture_output=True,
        text=True,
        check=False,
    )
    assert run.returncode == 0, run.stderr

    from corobot.cosim import Instance

    joints = urdf_dump(PANDA, [], [])["joints"]
    truth = Pinocchio(PANDA, joints)
    rng = np.random.default_rng(11)
    lo, hi = truth.model.lowerPositionLimit, truth.model.upperPositionLimit
    q0 = rng.uniform(lo + 0.3 * (hi - lo), hi - 0.3 * (hi - lo))
    dq0 = rng.uniform(-0.5, 0.5, 7)
    tau = rng.uniform(-5.0, 5.0, 7)
    plant = Instance("plant", urdf_fmu_dir / "ArmPlant_panda_torque.fmu")
    params = {
        **{f"q0[{j + 1}]": q0[j] for j in range(7)},
        **{f"dq0[{j + 1}]": dq0[j] for j in range(7)},
    }
    plant.initialize(0.0, params)
    u_vrs = [plant.variable(f"u[{j + 1}]").valueReference for j in range(7)]
    out_vrs = [
        plant.variable(f"{s}[{j + 1}]").valueReference for s in ("q", "dq") for j in range(7)
    ]
    q, dq = q0.copy(), dq0.copy()

    def accel(q, dq):
        return pin.aba(truth.model, truth.data, q, dq, tau)

    worst = 0.0
    try:
        for k in range(20):
            plant.fmu.setReal(u_vrs, list(tau))
            plant.fmu.doStep(currentCommunicationPoint=0.01 * k, communicationStepSize=0.01)
            for _ in range(10):
                h = 1e-3
                k1q, k1v = dq, accel(q, dq)
                k2q, k2v = dq + 0.5 * h * k1v, accel(q + 0.5 * h * k1q, dq + 0.5 * h * k1v)
                k3q, k3v = dq + 0.5 * h * k2v, accel(q + 0.5 * h * k2q, dq + 0.5 * h * k2v)
                k4q, k4v = dq + h * k3v, accel(q + h * k3q, dq + h * k3v)
                q = q + h / 6 * (k1q + 2 * k2q + 2 * k3q + k4q)
                dq = dq + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
            state = np.array(plant.fmu.getReal(out_vrs))
            worst = max(worst, np.abs(state - np.concatenate([q, dq])).max())
    finally:
        plant.free()
    print(f"max plant state error against pinocchio RK4 {worst:.2e}")
    assert worst <= TOLERANCE
    # Gravity and the torques moved the arm.
    assert np.abs(q - q0).max() > 1e-3
