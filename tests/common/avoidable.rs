//! Whether a robot-caused approach could have been avoided at all: the least worst closing
//! speed over every input in the robot's bounds, a linear programme solved with Clarabel
//! (an interior-point solver, independent of the controller's dual active set).
//!
//! In hindsight, with the human where it turned out to be: the sample's input `u` (held from
//! the previous state) gives the speed `dq' = dq + dt q''(u)`, within the speed limits (and,
//! for an acceleration robot, a speed from which each joint can still stop before its position
//! limits braking at its full input bound); each
//! pair's robot closing speed is `-g . dq'` with `g` the gradient of its distance over `q` at
//! the new state (finite differences of the referee's own distances). When even the best
//! input closes some pair faster than the referee's limit, the approach is outside the
//! guarantee: the arm was braking at its limits.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus};
use corobot_safety::robot::{InputKind, JointVector, Robot};

/// The state a sample started from and the sample length (s).
pub struct SampleStart {
    pub q: JointVector,
    pub dq: JointVector,
    pub dt: f64,
}

/// The least, over inputs within the bounds and speed limits, of the largest robot closing
/// speed (m/s) over the pairs of `gradients` (each `d d_p / d q` at the sample's end); `None`
/// when the programme could not be solved.
pub fn least_worst_closing(
    robot: &Robot,
    start: &SampleStart,
    gradients: &[JointVector],
) -> Option<f64> {
    let n = robot.dof();
    // q'' = A u + b over the sample.
    let (a, b) = match robot.input_kind() {
        InputKind::Acceleration => (
            nalgebra::DMatrix::identity(n, n),
            nalgebra::DVector::zeros(n),
        ),
        InputKind::Torque => {
            let m = robot.mass_matrix(&start.q).ok()?;
            let bias = robot.bias_forces(&start.q, &start.dq).ok()?;
            let m = m.fixed_view::<8, 8>(0, 0).clone_owned();
            let m_inv = nalgebra::DMatrix::from_fn(n, n, |i, j| m[(i, j)]).try_inverse()?;
            let minus_bias = nalgebra::DVector::from_fn(n, |i, _| -bias[i]);
            let b = &m_inv * minus_bias;
            (m_inv, b)
        }
    };
    let dq = nalgebra::DVector::from_fn(n, |i, _| start.dq[i]);
    let next_free = &dq + &b * start.dt;
    let (u_max, dq_max) = (robot.u_max(), robot.dq_max());
    // Variables [u, s]; rows G x <= h.
    let mut rows: Vec<(Vec<f64>, f64)> = Vec::new();
    for g in gradients {
        let g = nalgebra::DVector::from_fn(n, |i, _| g[i]);
        // -g . (next_free + dt A u) <= s
        let coef = -(a.transpose() * &g) * start.dt;
        let mut row: Vec<f64> = coef.iter().copied().collect();
        row.push(-1.0);
        rows.push((row, g.dot(&next_free)));
    }
    for j in 0..n {
        for sign in [1.0, -1.0] {
            let mut unit = vec![0.0; n + 1];
            unit[j] = sign;
            rows.push((unit, u_max[j]));
            let speed: Vec<f64> = (0..n)
                .map(|k| sign * start.dt * a[(j, k)])
                .chain([0.0])
                .collect();
            rows.push((speed, dq_max[j] - sign * next_free[j]));
        }
    }
    if robot.input_kind() == InputKind::Acceleration {
        for j in 0..n {
            rows.extend(viable_speed_rows(robot, start, j));
        }
    }
    solve_lp(n + 1, &rows)
}

/// For an acceleration robot, joint `j`'s next speed `v' = dq + dt u` bounded so that it can
/// still stop before its position limits braking at its full input bound `D = u_max`
/// (Del Prete 2018, discrete time): `q' + S(v') <= q_max` with `S(v) = v^2/(2D) + v dt/2` and
/// `q' = q + dt (v + v')/2`, i.e. `v' <= 2 D c / (D dt + sqrt(D^2 dt^2 + 2 D c))` with
/// `c = q_max - q - v dt/2` (mirrored for `q_min`). Left out where the joint is already past
/// that (`c < 0`): the referee then asks nothing of it.
fn viable_speed_rows(robot: &Robot, start: &SampleStart, j: usize) -> Vec<(Vec<f64>, f64)> {
    let n = robot.dof();
    let (q, v, dt) = (start.q[j], start.dq[j], start.dt);
    let decel = robot.u_max()[j];
    let highest = |room: f64| {
        let c = room - 0.5 * v * dt;
        (c >= 0.0).then(|| {
            let d_dt = decel * dt;
            2.0 * decel * c / (d_dt + (d_dt * d_dt + 2.0 * decel * c).sqrt())
        })
    };
    let mut rows = Vec::new();
    let mut unit = |sign: f64, bound: f64| {
        let mut row = vec![0.0; n + 1];
        row[j] = sign * dt;
        rows.push((row, bound));
    };
    // dq + dt u <= x_hi, and -(dq + dt u) <= x for the mirrored limit.
    if let Some(x_hi) = highest(robot.q_max()[j] - q) {
        unit(1.0, x_hi - v);
    }
    let mirrored_room = q - robot.q_min()[j];
    let c = mirrored_room + 0.5 * v * dt;
    if c >= 0.0 {
        let d_dt = decel * dt;
        let x = 2.0 * decel * c / (d_dt + (d_dt * d_dt + 2.0 * decel * c).sqrt());
        unit(-1.0, x + v);
    }
    rows
}

/// `min s` (the last variable) subject to `rows` (`g . x <= h`).
fn solve_lp(vars: usize, rows: &[(Vec<f64>, f64)]) -> Option<f64> {
    let m = rows.len();
    let colptr: Vec<usize> = (0..=vars).map(|c| c * m).collect();
    let rowval: Vec<usize> = (0..vars).flat_map(|_| 0..m).collect();
    let nzval: Vec<f64> = (0..vars)
        .flat_map(|c| rows.iter().map(move |r| r.0[c]))
        .collect();
    let a = CscMatrix::new(m, vars, colptr, rowval, nzval);
    let p = CscMatrix::zeros((vars, vars));
    let mut q = vec![0.0; vars];
    q[vars - 1] = 1.0;
    let h: Vec<f64> = rows.iter().map(|r| r.1).collect();
    let cones = [NonnegativeConeT(m)];
    let settings = DefaultSettings {
        verbose: false,
        ..DefaultSettings::default()
    };
    let mut solver = DefaultSolver::new(&p, &q, &a, &h, &cones, settings).ok()?;
    solver.solve();
    matches!(
        solver.solution.status,
        SolverStatus::Solved | SolverStatus::AlmostSolved
    )
    .then(|| solver.solution.x[vars - 1])
}
