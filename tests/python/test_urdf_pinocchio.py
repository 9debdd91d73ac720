"""Kinematics and dynamics of URDF robots that no one here wrote (the UR5 and Franka Panda of
example-robot-data) against pinocchio: every link frame, point Jacobians, M(q) and N(q, dq)
with gravity, at random states within the joint limits, to 1e-9; the torque Panda's plant
against pinocchio's forward dynamics, and the braking its controller counts on against
pinocchio's inverse dynamics."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from urdf_truth import PANDA, PANDA_TORQUE, UR5, Pinocchio, braking_limits, urdf_dump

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


def test_torque_plant_of_the_panda_integrates_pinocchios_forward_dynamics(panda_torque_fmus):
    """ArmPlant_panda_torque over 0.2 s under constant torques against RK4 (the plant's 1 ms
    steps) of pinocchio's articulated-body forward dynamics, gravity included."""
    from corobot.cosim import Instance

    urdf_fmu_dir, _ = panda_torque_fmus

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


def worst_braking_torque_share(truth: Pinocchio, q, dq, decel) -> float:
    """The largest |torque| / effort limit that braking every joint at once at |q''| = decel
    needs at (q, dq), by pinocchio's RNEA. For joint j the worst sign pattern is known:
    a_k = sign(M_jk N_j) decel_k makes |M_j a + N_j| = sum_k |M_jk| decel_k + |N_j|."""
    model, data = truth.model, truth.data
    m, bias = truth.mass_matrix(q), truth.bias_forces(q, dq)
    worst = 0.0
    for j in range(model.nv):
        signs = np.sign(m[j] * (bias[j] if bias[j] != 0.0 else 1.0))
        tau = pin.rnea(model, data, q, dq, np.where(signs == 0.0, 1.0, signs) * decel)
        worst = max(worst, abs(tau[j]) / model.effortLimit[j])
    return worst


def test_the_torque_pandas_braking_deceleration_is_within_its_effort_limits(panda_torque_fmus):
    """At random states within the position limits and the speed limits the controller
    enforces (and a little beyond: the acceleration drifts within a sample, which the 10 %
    torque reserve covers), braking every joint at once at the deceleration its joint limits
    count on needs torques within the URDF effort limits (pinocchio's inverse dynamics). The
    enforced speed limit is derated below the URDF's, and needs to be: at the URDF's, gravity
    and the velocity-dependent forces alone take nearly a whole effort limit (the shoulder's),
    which leaves no deceleration to count on. package_fmus says what it enforces."""
    braking = braking_limits(PANDA_TORQUE)
    truth = Pinocchio(PANDA, urdf_dump(PANDA, [], [])["joints"])
    decel, enforced = np.array(braking["decel"]), np.array(braking["dq_max"])
    model, rng = truth.model, np.random.default_rng(10)
    lo, hi = model.lowerPositionLimit, model.upperPositionLimit

    def states(speed_limit: np.ndarray, count: int):
        for k in range(count):
            # Every fourth state at a corner of the speed box, where the bias is largest.
            corner = k % 4 == 0
            unit = rng.choice([-1.0, 1.0], model.nv) if corner else rng.uniform(-1, 1, model.nv)
            yield rng.uniform(lo, hi), unit * speed_limit

    within = max(
        worst_braking_torque_share(truth, q, dq, decel) for q, dq in states(1.05 * enforced, 3000)
    )
    bias_at_urdf_speed = max(
        np.max(np.abs(truth.bias_forces(q, dq)) / model.effortLimit)
        for q, dq in states(model.velocityLimit, 4000)
    )
    print(
        f"speed fraction {braking['speed_fraction']:.3f}, enforced {enforced.round(3)} rad/s, "
        f"decel {decel.round(2)} rad/s^2: worst braking torque share {within:.3f} up to 1.05 "
        f"times the enforced speed limit; at the URDF's the bias alone takes "
        f"{bias_at_urdf_speed:.3f} of an effort limit"
    )
    assert within <= 1.0
    assert braking["speed_fraction"] < 1.0 and bias_at_urdf_speed > 0.95
    assert np.allclose(enforced, braking["speed_fraction"] * model.velocityLimit, rtol=1e-12)
    _, printed = panda_torque_fmus
    listed = ", ".join(f"{v:.3f}" for v in enforced)
    assert f"SafetyController_panda_torque: torque input, speed limits [{listed}] rad/s" in printed
