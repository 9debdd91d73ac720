//! The independent side of tests/methods.rs: the robots and humans under test, parry's
//! distances and normals, rates of the robot's points by central differences of the forward
//! kinematics, the robot integrated with its input held, generated inputs, Clarabel's QP and
//! the closed loops of the case studies.

use std::f64::consts::PI;

use corobot_safety::geometry::Vec3;
use corobot_safety::human::{
    body10_motion, disk_motion, CapsuleMotion, HumanDescription, HumanPose, HumanPoseRate,
};
use corobot_safety::models::{builtin_configs, FmuModel, ModelKind, Phase};
use corobot_safety::robot::{InputKind, JointVector, Robot};
use corobot_safety::safety::methods::MethodSettings;
use corobot_safety::safety::{
    Controller, ControllerInputs, ControllerModel, ControllerOutputs, SafetySettings, Status,
};
use nalgebra::DMatrix;
use rand::rngs::StdRng;
use rand::Rng;

/// A robot, the human its controller is built for, and the robot's characterised model
/// (built once: every controller of the tests shares it).
pub struct Subject {
    pub robot: Robot,
    pub human: HumanDescription,
    pub model: ControllerModel,
}

impl Subject {
    fn of(name: &str, human: HumanDescription) -> Self {
        let robot = Robot::builtin(name).unwrap();
        Self {
            model: ControllerModel::new(robot.clone()).unwrap(),
            robot,
            human,
        }
    }

    /// The planar arm (torque input, `Q = M(q)`) with the disk, and the m16ib (acceleration
    /// input, `Q = I`) with the body10.
    pub fn both() -> [Self; 2] {
        [
            Self::of("planar2", HumanDescription::disk_default()),
            Self::of("m16ib", HumanDescription::body10()),
        ]
    }

    pub fn name(&self) -> &str {
        self.robot.name()
    }

    /// Whether the human is the one-capsule disk.
    pub fn is_disk(&self) -> bool {
        self.human.capsules.len() == 1
    }

    /// The default settings of the human at the robot's sample time, with `method`.
    pub fn settings(&self, method: MethodSettings) -> SafetySettings {
        crate::common::human_settings(&self.human, self.robot.sample_time()).method(method)
    }

    /// A controller of the shared model with [`Self::settings`].
    pub fn controller(&self, method: MethodSettings) -> Controller {
        Controller::rebuilt(self.model.clone(), self.settings(method)).unwrap()
    }

    /// `dmin` of human capsule `j` (m).
    pub fn dmin(&self, j: usize) -> f64 {
        self.settings(MethodSettings::default()).capsule_dmin(j)
    }

    /// A uniform input within `factor` times the bounds.
    pub fn random_input(&self, rng: &mut StdRng, factor: f64) -> JointVector {
        let u_max = self.robot.u_max();
        let mut u = JointVector::zeros();
        for j in 0..self.robot.dof() {
            u[j] = factor * u_max[j] * rng.gen_range(-1.0..1.0);
        }
        u
    }

    /// The input box away from the position limits: the bounds, and for acceleration input
    /// the speed limits over one sample, `(±dq_max - dq) / dt`.
    pub fn input_box(&self, dq: &JointVector) -> (JointVector, JointVector) {
        let (u_max, dq_max, dt) = (
            self.robot.u_max(),
            self.robot.dq_max(),
            self.robot.sample_time(),
        );
        let (mut lo, mut hi) = (JointVector::zeros(), JointVector::zeros());
        for j in 0..self.robot.dof() {
            (lo[j], hi[j]) = (-u_max[j], u_max[j]);
            if self.robot.input_kind() == InputKind::Acceleration {
                lo[j] = lo[j].max((-dq_max[j] - dq[j]) / dt);
                hi[j] = hi[j].min((dq_max[j] - dq[j]) / dt);
            }
        }
        (lo, hi)
    }

    /// The QP's metric: `M(q)` for torque input, `I` for acceleration input.
    pub fn qp_metric(&self, q: &JointVector) -> DMatrix<f64> {
        let n = self.robot.dof();
        match self.robot.input_kind() {
            InputKind::Acceleration => DMatrix::identity(n, n),
            InputKind::Torque => {
                let m = self.robot.mass_matrix(q).unwrap();
                DMatrix::from_fn(n, n, |i, j| m[(i, j)])
            }
        }
    }

    /// Every output finite and `u` within the input bounds.
    pub fn assert_finite_and_bounded(&self, out: &ControllerOutputs, what: &str) {
        let u_max = self.robot.u_max();
        for j in 0..self.robot.dof() {
            assert!(out.u[j].is_finite(), "{what}: u[{j}] = {}", out.u[j]);
            assert!(
                out.u[j].abs() <= u_max[j] * (1.0 + 1e-9),
                "{what}: u[{j}] = {} beyond u_max {}",
                out.u[j],
                u_max[j]
            );
        }
        for (name, x) in [("phi", out.phi), ("d", out.d), ("d_dot", out.d_dot)] {
            assert!(x.is_finite(), "{what}: {name} = {x}");
        }
    }

    /// Extreme inputs within the validated ranges, from `base`: a human point on a robot
    /// capsule's axis, a human axis through it, capsules deep in each other, the fastest and
    /// the farthest human, the largest baseline control, the fastest joints and a joint far
    /// past its limit.
    pub fn extreme_inputs(&self, base: &ControllerInputs) -> Vec<(String, ControllerInputs)> {
        let robot = robot_capsules(&self.robot, &base.q);
        let mut out = Vec::new();
        let mut with = |what: &str, change: &dyn Fn(&mut ControllerInputs)| {
            let mut inputs = base.clone();
            change(&mut inputs);
            out.push((what.to_string(), inputs));
        };
        for (i, c) in robot.iter().enumerate() {
            let mid = (c.a + c.b) * 0.5;
            with(&format!("human point on robot axis {i}"), &|x| {
                x.human[0].a = mid;
                x.human[0].b = mid;
            });
            with(&format!("human axis through robot axis {i}"), &|x| {
                x.human[0].a = mid - Vec3::z() * 0.3;
                x.human[0].b = mid + Vec3::z() * 0.3;
                x.human[0].va = Vec3::new(0.0, 1.0, 0.0);
                x.human[0].vb = Vec3::new(0.0, 1.0, 0.0);
            });
        }
        with("every human capsule at one robot point", &|x| {
            for h in x.human.iter_mut() {
                h.a = robot[0].a;
                h.b = robot[0].a;
            }
        });
        with("human at 14.9 m/s", &|x| {
            for h in x.human.iter_mut() {
                h.va = Vec3::new(-14.9, 0.0, 0.0);
                h.vb = Vec3::new(-14.9, 0.0, 0.0);
            }
        });
        with("human 999 m away", &|x| {
            for h in x.human.iter_mut() {
                h.a = Vec3::new(999.0, 0.0, 0.0);
                h.b = Vec3::new(999.0, 0.0, 0.0);
            }
        });
        let (u_max, dq_max, q_max) = (self.robot.u_max(), self.robot.dq_max(), self.robot.q_max());
        with("u_ref at 999 u_max", &|x| x.u_ref = u_max * 999.0);
        with("joints at 9.9 dq_max", &|x| x.dq = dq_max * 9.9);
        with("joint 1 99 rad past its limit", &|x| {
            x.q[0] = q_max[0] + 99.0
        });
        out
    }
}

/// A capsule: axis ends and radius.
#[derive(Clone, Copy, Debug)]
pub struct Capsule3 {
    pub a: Vec3,
    pub b: Vec3,
    pub r: f64,
}

impl Capsule3 {
    /// The axis point at parameter `s` in [0, 1].
    pub fn at(&self, s: f64) -> Vec3 {
        self.a + (self.b - self.a) * s
    }
}

/// The robot's capsules at `q` (its forward kinematics).
pub fn robot_capsules(robot: &Robot, q: &JointVector) -> Vec<Capsule3> {
    let kin = robot.forward_kinematics(q);
    (0..robot.capsule_count())
        .map(|i| {
            let c = robot.capsule_world(&kin, i);
            Capsule3 {
                a: c.segment.a,
                b: c.segment.b,
                r: c.radius,
            }
        })
        .collect()
}

/// The human capsules of `motion` moved on by `t` (s) at their endpoint velocities.
pub fn human_capsules(subject: &Subject, motion: &[CapsuleMotion], t: f64) -> Vec<Capsule3> {
    motion
        .iter()
        .zip(&subject.human.capsules)
        .map(|(m, spec)| Capsule3 {
            a: m.a + m.va * t,
            b: m.b + m.vb * t,
            r: spec.radius,
        })
        .collect()
}

/// A robot capsule's contact with a human capsule, by parry's closest points of the axes.
#[derive(Clone, Copy, Debug)]
pub struct Contact {
    /// Surface distance (m).
    pub d: f64,
    /// Parameter of the robot's closest axis point.
    pub s: f64,
    /// Unit normal from the robot's closest axis point to the human's.
    pub n: Vec3,
}

fn parry_segment(c: &Capsule3) -> parry3d_f64::shape::Segment {
    use parry3d_f64::math::Vector;
    parry3d_f64::shape::Segment::new(
        Vector::new(c.a.x, c.a.y, c.a.z),
        Vector::new(c.b.x, c.b.y, c.b.z),
    )
}

/// The contact of `robot` and `human`; `None` where their axes (nearly) touch.
pub fn contact(robot: &Capsule3, human: &Capsule3) -> Option<Contact> {
    use parry3d_f64::math::Pose;
    use parry3d_f64::query::{closest_points, ClosestPoints};
    let points = closest_points(
        &Pose::IDENTITY,
        &parry_segment(robot),
        &Pose::IDENTITY,
        &parry_segment(human),
        f64::MAX,
    )
    .expect("parry supports segments");
    let ClosestPoints::WithinMargin(p, q) = points else {
        return None;
    };
    let (p, q) = (Vec3::new(p.x, p.y, p.z), Vec3::new(q.x, q.y, q.z));
    let axis = q - p;
    let length = axis.norm();
    if length < 1e-9 {
        return None;
    }
    let along = robot.b - robot.a;
    let s = if along.norm_squared() > 1e-24 {
        ((p - robot.a).dot(&along) / along.norm_squared()).clamp(0.0, 1.0)
    } else {
        0.0
    };
    Some(Contact {
        d: length - robot.r - human.r,
        s,
        n: axis / length,
    })
}

/// Surface distance of two capsules (m), `-(r1 + r2)` where the axes touch.
fn distance(robot: &Capsule3, human: &Capsule3) -> f64 {
    contact(robot, human).map_or(-(robot.r + human.r), |c| c.d)
}

/// Every pair's distance, robot-major.
fn pair_distances(robot: &[Capsule3], human: &[Capsule3]) -> Vec<f64> {
    robot
        .iter()
        .flat_map(|r| human.iter().map(move |h| distance(r, h)))
        .collect()
}

/// The rate along a joint-space direction `v` of every material point of the robot's axes,
/// by central differences of the forward kinematics at `q ± eps v`.
pub struct PointRates {
    plus: Vec<Capsule3>,
    minus: Vec<Capsule3>,
    eps: f64,
}

impl PointRates {
    /// Along `v` from `q`: with `v = dq`, the points' velocities.
    pub fn along(robot: &Robot, q: &JointVector, v: &JointVector) -> Self {
        let eps = 1e-6;
        Self {
            plus: robot_capsules(robot, &(q + v * eps)),
            minus: robot_capsules(robot, &(q - v * eps)),
            eps,
        }
    }

    /// One per joint: the columns of the points' Jacobians.
    pub fn jacobian(robot: &Robot, q: &JointVector) -> Vec<Self> {
        (0..robot.dof())
            .map(|j| {
                let mut e = JointVector::zeros();
                e[j] = 1.0;
                Self::along(robot, q, &e)
            })
            .collect()
    }

    /// The rate of the point at parameter `s` of robot capsule `i`'s axis.
    pub fn of(&self, i: usize, s: f64) -> Vec3 {
        (self.plus[i].at(s) - self.minus[i].at(s)) / (2.0 * self.eps)
    }
}

/// The robot's position `t` (s, either sign) after the state of `inputs` with `u` held:
/// exact for the double integrator, one RK4 step of the forward dynamics for torque input.
fn held_position(robot: &Robot, inputs: &ControllerInputs, u: &JointVector, t: f64) -> JointVector {
    match robot.input_kind() {
        InputKind::Acceleration => inputs.q + inputs.dq * t + u * (0.5 * t * t),
        InputKind::Torque => {
            let (mut q, mut dq) = (inputs.q, inputs.dq);
            crate::common::rk4_step(&mut q, &mut dq, t, |q, dq| {
                robot.forward_dynamics(q, dq, u).unwrap()
            });
            q
        }
    }
}

/// The robot point of a pair at the state of `inputs`: its speed towards the human and
/// `J_c^T n`, by central differences.
#[derive(Clone, Copy, Debug)]
pub struct PointTruth {
    pub approach: f64,
    pub speed_gain: JointVector,
}

/// Every pair's `d`, its robot point, and `(d', d'')` with the input held and the human at
/// constant velocity; `None` where the differences at two steps disagree (a closest point
/// switching feature within the stencil: the distance is not smooth there).
pub struct PairTruth {
    pub d: Vec<f64>,
    pub points: Vec<PointTruth>,
    pub rates: Vec<Option<(f64, f64)>>,
}

/// Step (s) of the central differences in time (and half of it).
const TIME_STEP: f64 = 1e-4;

/// [`PairTruth`] of the state of `inputs` under `u`.
pub fn fd_rates(subject: &Subject, inputs: &ControllerInputs, u: &JointVector) -> PairTruth {
    let robot = &subject.robot;
    let h = TIME_STEP;
    let at = |t: f64| {
        let q = held_position(robot, inputs, u, t);
        pair_distances(
            &robot_capsules(robot, &q),
            &human_capsules(subject, &inputs.human, t),
        )
    };
    let series: Vec<Vec<f64>> = [-h, -h / 2.0, 0.0, h / 2.0, h].map(at).to_vec();
    let n_pairs = series[2].len();
    let rates = (0..n_pairs)
        .map(|k| {
            let x: Vec<f64> = series.iter().map(|s| s[k]).collect();
            let d1 = [(x[4] - x[0]) / (2.0 * h), (x[3] - x[1]) / h];
            let d2 = [
                (x[4] - 2.0 * x[2] + x[0]) / (h * h),
                (x[3] - 2.0 * x[2] + x[1]) / (0.25 * h * h),
            ];
            // Richardson: the h^2 terms cancel.
            let (r1, r2) = ((4.0 * d1[1] - d1[0]) / 3.0, (4.0 * d2[1] - d2[0]) / 3.0);
            let smooth = (d2[0] - d2[1]).abs() < 1e-3 * (1.0 + r2.abs());
            smooth.then_some((r1, r2))
        })
        .collect();
    let caps = robot_capsules(robot, &inputs.q);
    let human = human_capsules(subject, &inputs.human, 0.0);
    let velocity = PointRates::along(robot, &inputs.q, &inputs.dq);
    let jacobian = PointRates::jacobian(robot, &inputs.q);
    let mut points = Vec::with_capacity(n_pairs);
    for (i, r) in caps.iter().enumerate() {
        for h in &human {
            let c = contact(r, h).expect("generated pairs have apart axes");
            let mut speed_gain = JointVector::zeros();
            for (j, column) in jacobian.iter().enumerate() {
                speed_gain[j] = c.n.dot(&column.of(i, c.s));
            }
            points.push(PointTruth {
                approach: c.n.dot(&velocity.of(i, c.s)),
                speed_gain,
            });
        }
    }
    PairTruth {
        d: series[2].clone(),
        points,
        rates,
    }
}

/// Generated inputs: a posture at least 0.3 rad inside the position limits, speeds within
/// 0.9 of the limits, a baseline within 1.2 of the bounds, and the human next to a random
/// point of a random robot capsule, its surface `gap` (m) away in a random horizontal
/// direction, moving mostly towards it. `None` where some pair's axes come within 1 cm
/// (no normal to measure).
pub fn random_inputs(
    subject: &Subject,
    rng: &mut StdRng,
    gap: (f64, f64),
) -> Option<ControllerInputs> {
    let robot = &subject.robot;
    let mut inputs = ControllerInputs::new(subject.human.capsules.len());
    let (q_min, q_max, dq_max, u_max) =
        (robot.q_min(), robot.q_max(), robot.dq_max(), robot.u_max());
    for j in 0..robot.dof() {
        inputs.q[j] = rng.gen_range(q_min[j] + 0.3..q_max[j] - 0.3);
        inputs.dq[j] = dq_max[j] * rng.gen_range(-0.9..0.9);
        inputs.u_ref[j] = u_max[j] * rng.gen_range(-1.2..1.2);
    }
    let caps = robot_capsules(robot, &inputs.q);
    let c = caps[rng.gen_range(0..caps.len())];
    let p = c.at(rng.gen_range(0.0..1.0));
    let angle: f64 = rng.gen_range(-PI..PI);
    let (dir, across) = (
        Vec3::new(angle.cos(), angle.sin(), 0.0),
        Vec3::new(-angle.sin(), angle.cos(), 0.0),
    );
    let g = rng.gen_range(gap.0..gap.1);
    let velocity = dir * -rng.gen_range(-0.3..1.0) + across * rng.gen_range(-0.5..0.5);
    if subject.is_disk() {
        let centre = p + dir * (c.r + subject.human.capsules[0].radius + g);
        inputs.human[0] = disk_motion(centre.x, centre.y, velocity.x, velocity.y);
    } else {
        let centre = p + dir * (c.r + 0.2 + g);
        let pose = HumanPose {
            x: centre.x,
            y: centre.y,
            yaw: rng.gen_range(-PI..PI),
            arm_reach: rng.gen_range(0.0..1.0),
        };
        let rate = HumanPoseRate {
            x: velocity.x,
            y: velocity.y,
            yaw: rng.gen_range(-0.5..0.5),
            arm_reach: rng.gen_range(-0.3..0.3),
        };
        inputs.human = body10_motion(&pose, &rate).to_vec();
    }
    let human = human_capsules(subject, &inputs.human, 0.0);
    for r in &caps {
        for h in &human {
            let axes = contact(r, h)?.d + r.r + h.r;
            if axes < 0.01 {
                return None;
            }
        }
    }
    Some(inputs)
}

/// The baseline of a closed loop.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Baseline {
    /// tests/case_studies.rs: the m16ib's joint PD swinging joint 1 on the +y side, the planar
    /// arm's computed torque on a speed loop to two alternating goals.
    CaseStudies,
    /// The shipped `Baseline` model of the robot (the FMU of scripts/run.sh's case studies):
    /// the m16ib tracking its tool circle, the planar arm driving to its goals.
    Model,
}

/// The shipped `Baseline` model of `robot`, initialised, and its value references.
struct BaselineModel {
    model: Box<dyn FmuModel>,
    q: Vec<u32>,
    dq: Vec<u32>,
    u_ref: Vec<u32>,
}

impl BaselineModel {
    fn new(robot: &Robot) -> Self {
        let id = format!("Baseline_{}", robot.name());
        let config = builtin_configs()
            .into_iter()
            .find(|c| c.kind == ModelKind::Baseline && c.model_identifier() == id)
            .expect("a built-in baseline");
        let mut model = config.build().unwrap();
        let vrs = |model: &dyn FmuModel, name: &str| -> Vec<u32> {
            (1..=robot.dof())
                .map(|j| {
                    let name = format!("{name}[{j}]");
                    let v = model.variables().iter().find(|v| v.name == name);
                    v.expect("a baseline variable").value_reference
                })
                .collect()
        };
        let (q, dq, u_ref) = (
            vrs(model.as_ref(), "q"),
            vrs(model.as_ref(), "dq"),
            vrs(model.as_ref(), "u_ref"),
        );
        model.exit_initialization(0.0).unwrap();
        Self {
            model,
            q,
            dq,
            u_ref,
        }
    }

    /// Its `u_ref` at state (`q`, `dq`).
    fn u_ref(&mut self, q: &JointVector, dq: &JointVector) -> JointVector {
        let mut u = JointVector::zeros();
        for (j, ((&vq, &vdq), &vu)) in self.q.iter().zip(&self.dq).zip(&self.u_ref).enumerate() {
            self.model.set_real(vq, q[j], Phase::Running).unwrap();
            self.model.set_real(vdq, dq[j], Phase::Running).unwrap();
            u[j] = self.model.get_real(vu).unwrap();
        }
        u
    }
}

/// A closed loop at the robot's sample time from home at rest, with the `baseline` and the
/// human of `track`: the double integrator exact, the torque robot by RK4 at 1 ms with the
/// torque held. `decide` answers each sample (the loop commits), and `observe` sees the
/// inputs, the answer and the state at the sample's end. Returns the smallest distance of the
/// run at the samples, by parry.
pub fn closed_loop(
    subject: &Subject,
    baseline: Baseline,
    controller: &mut Controller,
    track: &dyn Fn(f64) -> Vec<CapsuleMotion>,
    steps: usize,
    mut decide: impl FnMut(&mut Controller, &ControllerInputs) -> ControllerOutputs,
    mut observe: impl FnMut(&ControllerInputs, &ControllerOutputs, (&JointVector, &JointVector)),
) -> f64 {
    let robot = &subject.robot;
    let (n, dt) = (robot.dof(), robot.sample_time());
    assert_eq!(controller.effective_settings().dt, dt);
    let (mut q, mut dq) = (robot.home(), JointVector::zeros());
    let goals = [
        robot.home(),
        JointVector::from_column_slice(&[-1.2, 1.0, 0., 0., 0., 0., 0., 0.]),
    ];
    let mut goal = 1;
    let mut inputs = ControllerInputs::new(subject.human.capsules.len());
    let mut min_distance = f64::INFINITY;
    let u_max = robot.u_max();
    let mut model = (baseline == Baseline::Model).then(|| BaselineModel::new(robot));
    for k in 0..steps {
        let t = k as f64 * dt;
        inputs.human = track(t);
        let human = human_capsules(subject, &inputs.human, 0.0);
        for d in pair_distances(&robot_capsules(robot, &q), &human) {
            min_distance = min_distance.min(d);
        }
        let u_ref = match (&mut model, robot.input_kind()) {
            (Some(model), _) => model.u_ref(&q, &dq),
            (None, InputKind::Acceleration) => {
                let mut target = robot.home();
                target[0] = std::f64::consts::FRAC_PI_2 + 0.4 * (0.5 * t).sin();
                (target - q) * 4.0 - dq * 4.0
            }
            (None, InputKind::Torque) => {
                if (q - goals[goal]).norm() < 0.05 && dq.norm() < 0.05 {
                    goal = 1 - goal;
                }
                let m = robot.mass_matrix(&q).unwrap();
                let bias = robot.bias_forces(&q, &dq).unwrap();
                let speed = ((goals[goal] - q) * 1.5).map(|v| v.clamp(-0.8, 0.8));
                let mut u = m * ((speed - dq) * 6.0) + bias;
                for j in 0..n {
                    u[j] = u[j].clamp(-u_max[j], u_max[j]);
                }
                u
            }
        };
        (inputs.q, inputs.dq, inputs.u_ref) = (q, dq, u_ref);
        let out = decide(controller, &inputs);
        controller.commit(&inputs);
        assert!(
            out.u.iter().all(|x| x.is_finite()) && out.status != Status::InvalidInput,
            "step {k}: {out:?}"
        );
        let u = out.u;
        let (q1, dq1) = match robot.input_kind() {
            InputKind::Acceleration => (q + dq * dt + u * (0.5 * dt * dt), dq + u * dt),
            InputKind::Torque => {
                let (mut q1, mut dq1) = (q, dq);
                let h = 1e-3;
                for _ in 0..(dt / h).round() as usize {
                    crate::common::rk4_step(&mut q1, &mut dq1, h, |q, dq| {
                        robot.forward_dynamics(q, dq, &u).unwrap()
                    });
                }
                (q1, dq1)
            }
        };
        observe(&inputs, &out, (&q1, &dq1));
        if let Some(model) = &mut model {
            model.model.do_step(t, dt).unwrap();
        }
        (q, dq) = (q1, dq1);
    }
    min_distance
}
