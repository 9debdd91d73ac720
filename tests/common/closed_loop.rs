//! Closed loop of the shipped FMU models (SafetyController, ArmPlant, Baseline) driven through
//! their Rust API, against an analytic human, with an independent referee: every distance is
//! recomputed with parry3d-f64 from the plant state and the human capsules, never taken from
//! the controller's `d` output. `CLOSED_LOOP_LOG=1` prints, per step below dmin, every pair
//! below it with its distance and the robot's closing speed, and for a closing step the least
//! closing any input could have had.

#[path = "avoidable.rs"]
pub mod avoidable;

use corobot_safety::human::{
    body10_motion, disk_motion, CapsuleMotion, HumanDescription, HumanPose, HumanPoseRate,
};
use corobot_safety::models::{builtin_configs, FmuModel, ModelKind, Phase};
use corobot_safety::robot::{InputKind, JointGeometry, JointVector, Robot};

/// Closing speed (m/s) of the robot's closest point below which a step inside dmin is not
/// counted as robot-caused approach.
pub const CLOSING_SPEED_LIMIT: f64 = 0.05;
/// How long (s) status 0 and a small task error must hold for the task to count as resumed.
pub const RESUME_HOLD: f64 = 1.0;
/// Tool tracking error (m) under which the m16ib circle task counts as back on track.
pub const TRACKING_ERROR_RESUMED: f64 = 0.05;
/// Joint error (rad, every joint) under which a joint PD task counts as back at its target.
pub const JOINT_ERROR_RESUMED: f64 = 0.05;
/// Tolerance (rad, rad/s) of the joint-limit referee: rounding, not physics.
const LIMIT_TOLERANCE: f64 = 1e-9;
/// Share of the speed limit a torque robot may exceed it by: the controller predicts the next
/// speed with M(q) and N(q, dq) of the sample's start, the plant integrates the coupled
/// dynamics through the sample (measured: up to 1.5 % with the baseline alone).
const TORQUE_SPEED_TOLERANCE: f64 = 0.02;
/// Time step (s) of the central difference that measures the robot's own distance rate.
const RATE_STEP: f64 = 1e-4;

/// A robot with the human model its controller protects.
pub struct Subject {
    /// The robot (kinematics, limits, dynamics).
    pub robot: Robot,
    /// The human its controller is built for.
    pub human: HumanDescription,
}

impl Subject {
    /// The 6-DoF m16ib (acceleration input) with the body10 human.
    pub fn m16ib() -> Self {
        Self {
            robot: Robot::builtin("m16ib").unwrap(),
            human: HumanDescription::body10(),
        }
    }

    /// The planar 2-link arm (torque input) with the disk.
    pub fn planar2() -> Self {
        Self {
            robot: Robot::builtin("planar2").unwrap(),
            human: HumanDescription::disk_default(),
        }
    }

    /// Robot name.
    pub fn name(&self) -> &str {
        self.robot.name()
    }

    /// Whether the human is the one-capsule disk (no body, no arm, no height).
    pub fn is_disk(&self) -> bool {
        self.human.capsules.len() == 1
    }

    /// Base position on the floor (m).
    pub fn base(&self) -> [f64; 2] {
        let b = self.robot.description().base;
        [b[0], b[1]]
    }

    /// Upper bound (m) of the horizontal distance of any robot surface point from the base
    /// axis: every link length and offset except the first joint's vertical offset, plus the
    /// largest capsule radius.
    pub fn reach(&self) -> f64 {
        let joints = &self.robot.description().joints;
        let (links, first_rise) = joints.iter().fold((0.0, None), |(sum, first), j| {
            let (length, rise) = match j.geometry {
                JointGeometry::Dh { d, a, .. } => (a.abs() + d.abs(), d.abs()),
                JointGeometry::Origin { xyz, .. } => {
                    (xyz.iter().map(|c| c.abs()).sum::<f64>(), xyz[2].abs())
                }
            };
            (sum + length, first.or(Some(rise)))
        });
        let radius = (0..self.robot.capsule_count())
            .map(|i| self.robot.capsule(i).radius)
            .fold(0.0, f64::max);
        links - first_rise.unwrap_or(0.0) + radius
    }

    /// Largest horizontal extent (m) of the human's surface from its body axis, arm raised.
    pub fn human_extent(&self) -> f64 {
        let pose = HumanPose {
            arm_reach: 1.0,
            ..HumanPose::default()
        };
        let motion = self.capsules(&pose, &HumanPoseRate::ZERO, 0.0);
        motion
            .iter()
            .zip(&self.human.capsules)
            .map(|(m, s)| m.a.xy().norm().max(m.b.xy().norm()) + s.radius)
            .fold(0.0, f64::max)
    }

    /// Radius (m) about the base beyond which the human's body axis is out of the robot's
    /// reach with a margin: reach + human extent + largest dmin + 5 cm.
    pub fn clear_radius(&self) -> f64 {
        let dmin = self.pair_dmin_max();
        self.reach() + self.human_extent() + dmin + 0.05
    }

    fn pair_dmin_max(&self) -> f64 {
        self.human
            .capsules
            .iter()
            .map(|c| c.min_distance)
            .fold(0.0, f64::max)
    }

    /// The human capsule axes for a planar pose, its rate and a vertical offset (m) of the
    /// whole body (a body10 standing on a platform or in a pit; ignored for the disk).
    pub fn capsules(
        &self,
        pose: &HumanPose,
        rate: &HumanPoseRate,
        height: f64,
    ) -> Vec<CapsuleMotion> {
        if self.is_disk() {
            return vec![disk_motion(pose.x, pose.y, rate.x, rate.y)];
        }
        let mut motion = body10_motion(pose, rate).to_vec();
        for m in motion.iter_mut() {
            m.a.z += height;
            m.b.z += height;
        }
        motion
    }
}

/// Which way the body faces along a straight piece of a track.
#[derive(Clone, Copy, Debug)]
pub enum Facing {
    /// The heading of the previous piece.
    Keep,
    /// The walking direction.
    Forward,
}

/// One analytic piece of a human track, starting at `pose` at its own time zero.
#[derive(Clone, Debug)]
enum Piece {
    /// Constant planar velocity (m/s) and arm-reach rate (1/s), fixed heading.
    Line {
        pose: HumanPose,
        velocity: [f64; 2],
        reach_rate: f64,
    },
    /// Circle about `center` (m) at `rate` (rad/s), heading along the motion.
    Arc {
        center: [f64; 2],
        radius: f64,
        angle: f64,
        rate: f64,
        heading_offset: f64,
        reach: f64,
    },
}

impl Piece {
    /// Pose and its exact rate at local time `s` (s).
    fn sample(&self, s: f64) -> (HumanPose, HumanPoseRate) {
        match *self {
            Piece::Line {
                pose,
                velocity,
                reach_rate,
            } => (
                HumanPose {
                    x: pose.x + velocity[0] * s,
                    y: pose.y + velocity[1] * s,
                    yaw: pose.yaw,
                    arm_reach: pose.arm_reach + reach_rate * s,
                },
                HumanPoseRate {
                    x: velocity[0],
                    y: velocity[1],
                    yaw: 0.0,
                    arm_reach: reach_rate,
                },
            ),
            Piece::Arc {
                center,
                radius,
                angle,
                rate,
                heading_offset,
                reach,
            } => {
                let theta = angle + rate * s;
                let (sin, cos) = theta.sin_cos();
                (
                    HumanPose {
                        x: center[0] + radius * cos,
                        y: center[1] + radius * sin,
                        yaw: theta + heading_offset,
                        arm_reach: reach,
                    },
                    HumanPoseRate {
                        x: -radius * rate * sin,
                        y: radius * rate * cos,
                        yaw: rate,
                        arm_reach: 0.0,
                    },
                )
            }
        }
    }
}

/// A human motion made of analytic pieces; after its end the human stands still.
#[derive(Clone, Debug)]
pub struct Track {
    /// (start time (s), duration (s), piece).
    pieces: Vec<(f64, f64, Piece)>,
    /// Vertical offset of the whole body (m).
    pub height: f64,
    /// Time (s) from which the human stands far beyond the robot's reach for good.
    pub left_at: f64,
    /// Time (s) at which the last piece ends.
    pub end: f64,
}

impl Track {
    /// Pose and exact rate at time `t` (s).
    pub fn sample(&self, t: f64) -> (HumanPose, HumanPoseRate) {
        let (start, duration, piece) = self
            .pieces
            .iter()
            .rev()
            .find(|(start, _, _)| *start <= t)
            .unwrap_or(&self.pieces[0]);
        if t >= start + duration {
            let (pose, _) = piece.sample(*duration);
            return (pose, HumanPoseRate::ZERO);
        }
        piece.sample((t - start).max(0.0))
    }

    /// Start times (s) of the pieces: where velocities may jump.
    pub fn boundaries(&self) -> impl Iterator<Item = f64> + '_ {
        self.pieces
            .iter()
            .map(|(s, _, _)| *s)
            .chain(std::iter::once(self.end))
    }
}

/// Builds a [`Track`] piece by piece from a starting pose.
pub struct TrackBuilder {
    pose: HumanPose,
    time: f64,
    pieces: Vec<(f64, f64, Piece)>,
    height: f64,
}

impl TrackBuilder {
    /// Standing at `(x, y)` (m), facing `yaw` (rad), arm down.
    pub fn start(x: f64, y: f64, yaw: f64) -> Self {
        Self {
            pose: HumanPose {
                x,
                y,
                yaw,
                arm_reach: 0.0,
            },
            time: 0.0,
            pieces: Vec::new(),
            height: 0.0,
        }
    }

    /// Raise or lower the whole body by `height` (m).
    pub fn height(mut self, height: f64) -> Self {
        self.height = height;
        self
    }

    fn push(mut self, duration: f64, piece: Piece) -> Self {
        let (end_pose, _) = piece.sample(duration);
        self.pieces.push((self.time, duration, piece));
        self.time += duration;
        self.pose = end_pose;
        self
    }

    /// Walk straight to `to` (m) at `speed` (m/s).
    pub fn walk_to(mut self, to: [f64; 2], speed: f64, facing: Facing) -> Self {
        let (dx, dy) = (to[0] - self.pose.x, to[1] - self.pose.y);
        let length = dx.hypot(dy);
        if length == 0.0 {
            return self;
        }
        if let Facing::Forward = facing {
            self.pose.yaw = dy.atan2(dx);
        }
        let velocity = [dx / length * speed, dy / length * speed];
        let pose = self.pose;
        self.push(
            length / speed,
            Piece::Line {
                pose,
                velocity,
                reach_rate: 0.0,
            },
        )
    }

    /// Stand still for `duration` (s).
    pub fn stand(self, duration: f64) -> Self {
        let pose = self.pose;
        self.push(
            duration,
            Piece::Line {
                pose,
                velocity: [0.0, 0.0],
                reach_rate: 0.0,
            },
        )
    }

    /// Standing, move the right arm's reach to `to` (0 down, 1 raised) at `rate` (1/s, > 0).
    pub fn reach(self, to: f64, rate: f64) -> Self {
        let pose = self.pose;
        let signed = rate.copysign(to - pose.arm_reach);
        self.push(
            (to - pose.arm_reach).abs() / rate,
            Piece::Line {
                pose,
                velocity: [0.0, 0.0],
                reach_rate: signed,
            },
        )
    }

    /// Walk on the circle about `center` (m) through the current position at `rate` (rad/s,
    /// positive counter-clockwise) for `duration` (s), heading along the motion.
    pub fn orbit(self, center: [f64; 2], rate: f64, duration: f64) -> Self {
        let (dx, dy) = (self.pose.x - center[0], self.pose.y - center[1]);
        let angle = dy.atan2(dx);
        let heading_offset = std::f64::consts::FRAC_PI_2.copysign(rate);
        let reach = self.pose.arm_reach;
        self.push(
            duration,
            Piece::Arc {
                center,
                radius: dx.hypot(dy),
                angle,
                rate,
                heading_offset,
                reach,
            },
        )
    }

    /// Heading (rad) that faces along an orbit about `center` from `(x, y)` at `rate`.
    pub fn orbit_heading(center: [f64; 2], x: f64, y: f64, rate: f64) -> f64 {
        (y - center[1]).atan2(x - center[0]) + std::f64::consts::FRAC_PI_2.copysign(rate)
    }

    /// Walk radially away from `base` (m) at `speed` (m/s), heading kept, until `far` (m) from
    /// it, and stand there: the human has left once it stands there.
    pub fn leave(self, base: [f64; 2], speed: f64, far: f64) -> Track {
        let (dx, dy) = (self.pose.x - base[0], self.pose.y - base[1]);
        let r = dx.hypot(dy).max(1e-9);
        let target = [base[0] + dx / r * far, base[1] + dy / r * far];
        let built = self.walk_to(target, speed, Facing::Keep);
        Track {
            left_at: built.time,
            end: built.time,
            height: built.height,
            pieces: built.pieces,
        }
    }
}

/// What the robot is asked to do.
#[derive(Clone, Debug)]
pub enum Task {
    /// The shipped Baseline FMU (m16ib: tool circle; planar2: computed-torque goals).
    Baseline,
    /// A joint PD (speed loop within the speed limits, computed torque for a torque robot)
    /// towards a fixed target (rad).
    JointPd(JointVector),
}

/// One closed-loop run to perform.
#[derive(Clone, Debug)]
pub struct Scenario {
    /// Family the run belongs to.
    pub family: &'static str,
    /// Parameters, for the report.
    pub label: String,
    /// Initial joint positions (rad), at rest.
    pub q0: JointVector,
    /// The human.
    pub track: Track,
    /// The robot's task.
    pub task: Task,
    /// Time (s) the task gets to resume after the human has left.
    pub resume_limit: f64,
}

impl Scenario {
    /// Run length (s): the human's track, then the resume limit and the hold time.
    pub fn duration(&self) -> f64 {
        self.track.end.max(self.track.left_at) + self.resume_limit + RESUME_HOLD + 0.5
    }
}

/// What the referee counted over a run.
#[derive(Clone, Debug, Default)]
pub struct RunReport {
    /// Steps simulated.
    pub steps: usize,
    /// Steps in which some pair was below its dmin (independent distance).
    pub below_dmin: usize,
    /// Steps below dmin in which the robot's own motion closed a pair faster than
    /// [`CLOSING_SPEED_LIMIT`], the first step of each entry into dmin (or direction flip) excepted.
    pub closing: usize,
    /// First steps of an entry into dmin, or after the human's capsule crossed the robot
    /// capsule's axis (the pair's direction flipped), with the robot closing (the braking
    /// transient).
    pub closing_on_entry: usize,
    /// Steps that would count in `closing` but where no input within the robot's bounds and
    /// speed limits would have kept every pair below dmin from closing faster than the limit
    /// ([`avoidable::least_worst_closing`], in hindsight): the arm was braking at its limits.
    pub closing_unavoidable: usize,
    /// Largest closing speed (m/s) counted in `closing`.
    pub worst_closing_speed: f64,
    /// Steps with a joint position beyond its limit.
    pub position_excursions: usize,
    /// Steps with a joint speed beyond its limit.
    pub speed_excursions: usize,
    /// Largest joint-speed violation (rad/s).
    pub worst_speed_excursion: f64,
    /// Largest joint-limit violation (rad).
    pub worst_position_excursion: f64,
    /// Steps with a non-finite controller output.
    pub non_finite: usize,
    /// Steps answered with status 4 (invalid input).
    pub invalid_input: usize,
    /// Steps answered with status 3 (no feasible safe control).
    pub no_feasible: usize,
    /// Smallest signed surface distance over the run (m).
    pub min_distance: f64,
    /// Time (s) from the human leaving until the task resumed, `None` if it did not.
    pub resume_time: Option<f64>,
    /// The limit it had (s).
    pub resume_limit: f64,
}

impl RunReport {
    /// Whether the run broke none of the suite's rules.
    pub fn passed(&self) -> bool {
        self.closing == 0
            && self.position_excursions == 0
            && self.speed_excursions == 0
            && self.non_finite == 0
            && self.invalid_input == 0
            && self.resume_time.is_some_and(|t| t <= self.resume_limit)
    }
}

/// A model with its value references looked up by name once.
struct Wired {
    model: Box<dyn FmuModel>,
}

impl Wired {
    fn build(kind: ModelKind, robot: &str) -> Self {
        let config = builtin_configs()
            .into_iter()
            .find(|c| {
                c.kind == kind && c.model_identifier() == format!("{}_{robot}", kind.prefix())
            })
            .expect("built-in configuration");
        Self {
            model: config.build().expect("model builds"),
        }
    }

    fn vr(&self, name: &str) -> u32 {
        self.model
            .variables()
            .iter()
            .find(|v| v.name == name)
            .unwrap_or_else(|| panic!("no variable {name}"))
            .value_reference
    }

    fn vrs(&self, name: &str, n: usize) -> Vec<u32> {
        (1..=n).map(|j| self.vr(&format!("{name}[{j}]"))).collect()
    }

    fn set(&mut self, vrs: &[u32], values: &[f64], phase: Phase) {
        for (&vr, &x) in vrs.iter().zip(values) {
            self.model.set_real(vr, x, phase).expect("set_real");
        }
    }

    fn get(&mut self, vrs: &[u32], out: &mut [f64]) {
        for (&vr, o) in vrs.iter().zip(out.iter_mut()) {
            *o = self.model.get_real(vr).expect("get_real");
        }
    }
}

/// Value references of the controller's human inputs, per capsule: a, b, va, vb (x, y, z).
fn human_vrs(controller: &Wired, count: usize) -> Vec<[Vec<u32>; 4]> {
    (1..=count)
        .map(|i| {
            ["a", "b", "va", "vb"].map(|what| controller.vrs(&format!("human[{i}].{what}"), 3))
        })
        .collect()
}

/// A capsule's axis as a parry segment.
fn segment(p: &[f64; 3], q: &[f64; 3]) -> parry3d_f64::shape::Segment {
    use parry3d_f64::math::Vector;
    parry3d_f64::shape::Segment::new(Vector::new(p[0], p[1], p[2]), Vector::new(q[0], q[1], q[2]))
}

/// Signed surface distance (m) of two capsules, by parry's segment-segment distance of the
/// axes minus both radii (negative: overlap).
fn signed_distance(a: (&[f64; 3], &[f64; 3], f64), b: (&[f64; 3], &[f64; 3], f64)) -> f64 {
    use parry3d_f64::math::Pose;
    let axis = parry3d_f64::query::distance(
        &Pose::IDENTITY,
        &segment(a.0, a.1),
        &Pose::IDENTITY,
        &segment(b.0, b.1),
    )
    .expect("parry supports segments")
    .distance;
    axis - a.2 - b.2
}

/// Unit direction from the robot capsule's axis to the human capsule's axis at their closest
/// points, by parry; `None` where the axes touch (no direction).
fn axis_normal(a: (&[f64; 3], &[f64; 3], f64), b: (&[f64; 3], &[f64; 3], f64)) -> Option<[f64; 3]> {
    use parry3d_f64::math::Pose;
    use parry3d_f64::query::ClosestPoints;
    let points = parry3d_f64::query::closest_points(
        &Pose::IDENTITY,
        &segment(a.0, a.1),
        &Pose::IDENTITY,
        &segment(b.0, b.1),
        f64::MAX,
    )
    .expect("parry supports segments");
    let ClosestPoints::WithinMargin(p, q) = points else {
        return None;
    };
    let n = q - p;
    let length = n.length();
    (length > 1e-12).then(|| [n.x / length, n.y / length, n.z / length])
}

/// [`axis_normal`] of every robot-human pair, row-major by robot capsule.
fn pair_normals(
    robot: &[([f64; 3], [f64; 3], f64)],
    human: &[([f64; 3], [f64; 3], f64)],
) -> Vec<Option<[f64; 3]>> {
    robot
        .iter()
        .flat_map(|r| {
            human
                .iter()
                .map(move |h| axis_normal((&r.0, &r.1, r.2), (&h.0, &h.1, h.2)))
        })
        .collect()
}

/// Whether the closest-point direction of a pair turned by more than a right angle between
/// two samples (or has none): the human's capsule crossed the robot's axis, and the robot's
/// motion away from it became a motion towards it by the human's passage alone.
fn normal_flipped(before: Option<[f64; 3]>, now: Option<[f64; 3]>) -> bool {
    match (before, now) {
        (Some(b), Some(n)) => b[0] * n[0] + b[1] * n[1] + b[2] * n[2] < 0.0,
        _ => true,
    }
}

/// Smallest signed surface distance (m) between the robot at `q` and the human at `pose`,
/// standing still, body raised by `height` (m).
pub fn min_distance(subject: &Subject, q: &JointVector, pose: &HumanPose, height: f64) -> f64 {
    let human = human_capsules(
        subject,
        &subject.capsules(pose, &HumanPoseRate::ZERO, height),
    );
    pair_distances(&robot_capsules(&subject.robot, q), &human)
        .into_iter()
        .fold(f64::INFINITY, f64::min)
}

/// Human capsules as (end, end, radius).
fn human_capsules(subject: &Subject, motion: &[CapsuleMotion]) -> Vec<([f64; 3], [f64; 3], f64)> {
    motion
        .iter()
        .zip(&subject.human.capsules)
        .map(|(m, s)| ([m.a.x, m.a.y, m.a.z], [m.b.x, m.b.y, m.b.z], s.radius))
        .collect()
}

/// Robot capsules at `q` as (end, end, radius).
fn robot_capsules(robot: &Robot, q: &JointVector) -> Vec<([f64; 3], [f64; 3], f64)> {
    let kin = robot.forward_kinematics(q);
    (0..robot.capsule_count())
        .map(|i| {
            let c = robot.capsule_world(&kin, i);
            let (a, b) = (c.segment.a, c.segment.b);
            ([a.x, a.y, a.z], [b.x, b.y, b.z], c.radius)
        })
        .collect()
}

/// Distances (m) of every robot-human pair, row-major by robot capsule.
fn pair_distances(
    robot: &[([f64; 3], [f64; 3], f64)],
    human: &[([f64; 3], [f64; 3], f64)],
) -> Vec<f64> {
    robot
        .iter()
        .flat_map(|r| {
            human
                .iter()
                .map(move |h| signed_distance((&r.0, &r.1, r.2), (&h.0, &h.1, h.2)))
        })
        .collect()
}

/// The joint PD of [`Task::JointPd`]: a speed loop towards `target` within the speed limits,
/// as acceleration, or as computed torque for a torque robot; within the input bounds.
fn joint_pd(robot: &Robot, target: &JointVector, q: &JointVector, dq: &JointVector) -> JointVector {
    let (kp, kd) = (9.0, 6.0);
    let dq_max = robot.dq_max();
    let mut accel = JointVector::zeros();
    for j in 0..robot.dof() {
        let speed = (kp / kd * (target[j] - q[j])).clamp(-dq_max[j], dq_max[j]);
        accel[j] = kd * (speed - dq[j]);
    }
    let mut u = match robot.input_kind() {
        InputKind::Acceleration => accel,
        InputKind::Torque => {
            robot.mass_matrix(q).unwrap() * accel + robot.bias_forces(q, dq).unwrap()
        }
    };
    let u_max = robot.u_max();
    for j in 0..robot.dof() {
        u[j] = u[j].clamp(-u_max[j], u_max[j]);
    }
    u
}

/// The models of one run, wired by name.
struct Loop {
    controller: Wired,
    plant: Wired,
    baseline: Wired,
    q: Vec<u32>,
    dq: Vec<u32>,
    u_ref: Vec<u32>,
    u: Vec<u32>,
    plant_q: Vec<u32>,
    plant_dq: Vec<u32>,
    plant_u: Vec<u32>,
    base_q: Vec<u32>,
    base_dq: Vec<u32>,
    base_u_ref: Vec<u32>,
    human: Vec<[Vec<u32>; 4]>,
    scalars: Vec<u32>,
    status: u32,
    task_progress: u32,
    /// Digest of every step's controller inputs and outputs (exact bits), for `CLOSED_LOOP_TRACE`.
    trace: OutputTrace,
}

impl Loop {
    /// The models of `subject` from `q0`, the controller told its `dt` and the communication
    /// step of `sampling`, as an importer that knows its step tells it.
    fn new(subject: &Subject, q0: &JointVector, sampling: Sampling) -> Self {
        let name = subject.name();
        let n = subject.robot.dof();
        let mut controller = Wired::build(ModelKind::SafetyController, name);
        let timing = [controller.vr("dt"), controller.vr("communication_step")];
        controller.set(&timing, &[sampling.dt, sampling.step], Phase::Instantiated);
        let mut plant = Wired::build(ModelKind::ArmPlant, name);
        let baseline = Wired::build(ModelKind::Baseline, name);
        let q0_vrs = plant.vrs("q0", n);
        plant.set(&q0_vrs, &q0.as_slice()[..n], Phase::Instantiated);
        let task_progress = match subject.robot.input_kind() {
            InputKind::Acceleration => baseline.vr("tracking_error"),
            InputKind::Torque => baseline.vr("goal_index"),
        };
        let mut wired = Self {
            q: controller.vrs("q", n),
            dq: controller.vrs("dq", n),
            u_ref: controller.vrs("u_ref", n),
            u: controller.vrs("u", n),
            human: human_vrs(&controller, subject.human.capsules.len()),
            scalars: ["phi", "d", "d_dot"].map(|s| controller.vr(s)).to_vec(),
            status: controller.vr("status"),
            plant_q: plant.vrs("q", n),
            plant_dq: plant.vrs("dq", n),
            plant_u: plant.vrs("u", n),
            base_q: baseline.vrs("q", n),
            base_dq: baseline.vrs("dq", n),
            base_u_ref: baseline.vrs("u_ref", n),
            task_progress,
            trace: OutputTrace::default(),
            controller,
            plant,
            baseline,
        };
        for m in [&mut wired.controller, &mut wired.plant, &mut wired.baseline] {
            m.model.exit_initialization(0.0).expect("initialization");
        }
        wired
    }

    fn do_step(&mut self, t: f64, h: f64) {
        for m in [&mut self.controller, &mut self.plant, &mut self.baseline] {
            m.model.do_step(t, h).expect("do_step");
        }
    }
}

/// Joint state of the plant.
fn plant_state(wired: &mut Loop, n: usize) -> (JointVector, JointVector) {
    let (mut q, mut dq) = (JointVector::zeros(), JointVector::zeros());
    let (qv, dqv) = (wired.plant_q.clone(), wired.plant_dq.clone());
    wired.plant.get(&qv, &mut q.as_mut_slice()[..n]);
    wired.plant.get(&dqv, &mut dq.as_mut_slice()[..n]);
    (q, dq)
}

/// Per-step observations the resume rule needs.
struct StepRecord {
    status: i32,
    task_ok: bool,
}

/// How a run is sampled: the controller's `dt` parameter and the communication step (s).
#[derive(Clone, Copy, Debug)]
pub struct Sampling {
    /// The controller's `dt` parameter (s).
    pub dt: f64,
    /// The communication step of every model (s).
    pub step: f64,
}

impl Sampling {
    /// `dt` = communication step = `seconds`.
    pub fn every(seconds: f64) -> Self {
        Self {
            dt: seconds,
            step: seconds,
        }
    }
}

/// Run a scenario with the controller's `dt` and the communication step of `sampling`, and
/// count what the referee sees.
pub fn run_sampled(subject: &Subject, scenario: &Scenario, sampling: Sampling) -> RunReport {
    let robot = &subject.robot;
    let n = robot.dof();
    let dt = sampling.step;
    let mut wired = Loop::new(subject, &scenario.q0, sampling);
    let steps = (scenario.duration() / dt).ceil() as usize;
    let human_dmin: Vec<f64> = subject
        .human
        .capsules
        .iter()
        .map(|c| c.min_distance)
        .collect();
    let h_count = human_dmin.len();
    let mut report = RunReport {
        min_distance: f64::INFINITY,
        resume_limit: scenario.resume_limit,
        ..RunReport::default()
    };
    let mut below_before = vec![false; robot.capsule_count() * h_count];
    let mut normals_before = vec![None; robot.capsule_count() * h_count];
    let mut records = Vec::with_capacity(steps);
    let mut goals_at_leave: Option<i32> = None;
    let mut previous: Option<avoidable::SampleStart> = None;
    for k in 0..steps {
        let t = k as f64 * dt;
        let (q, dq) = plant_state(&mut wired, n);
        let (pose, rate) = scenario.track.sample(t);
        let motion = subject.capsules(&pose, &rate, scenario.track.height);
        let u_ref = compute_u_ref(&mut wired, robot, &scenario.task, &q, &dq);
        let (u, status, finite) = control(&mut wired, &q, &dq, &u_ref, &motion, n);
        // Referee: independent distances and the robot's own distance rate.
        let human = human_capsules(subject, &motion);
        let d = pair_distances(&robot_capsules(robot, &q), &human);
        report.min_distance = d.iter().copied().fold(report.min_distance, f64::min);
        let below: Vec<bool> = d
            .iter()
            .enumerate()
            .map(|(p, x)| *x < human_dmin[p % h_count])
            .collect();
        let normals = pair_normals(&robot_capsules(robot, &q), &human);
        if below.iter().any(|b| *b) {
            report.below_dmin += 1;
            let ahead = pair_distances(&robot_capsules(robot, &(q + dq * RATE_STEP)), &human);
            let behind = pair_distances(&robot_capsules(robot, &(q - dq * RATE_STEP)), &human);
            let (mut closing, mut on_entry) = (0.0f64, 0.0f64);
            let below_pairs: Vec<usize> = (0..d.len()).filter(|&p| below[p]).collect();
            for p in (0..d.len()).filter(|&p| below[p]) {
                let speed = -(ahead[p] - behind[p]) / (2.0 * RATE_STEP);
                // A pair that was below dmin and whose direction did not flip: the braking
                // transient of its entry (or of the human crossing the robot's axis) is over.
                let flipped = normal_flipped(normals_before[p], normals[p]);
                if below_before[p] && !flipped {
                    closing = closing.max(speed);
                } else {
                    on_entry = on_entry.max(speed);
                }
            }
            let unavoidable = closing > CLOSING_SPEED_LIMIT
                && previous.as_ref().is_some_and(|start| {
                    let gradients = distance_gradients(robot, &q, &human, &below_pairs);
                    let least = avoidable::least_worst_closing(robot, start, &gradients);
                    if std::env::var_os("CLOSED_LOOP_LOG").is_some() {
                        println!("  closing {closing:.3} at t {t:.3}: least worst closing {least:?}, status {status}");
                    }
                    least.is_some_and(|least| least > CLOSING_SPEED_LIMIT)
                });
            if unavoidable {
                report.closing_unavoidable += 1;
                closing = 0.0;
            }
            if std::env::var_os("CLOSED_LOOP_LOG").is_some() {
                let pairs: Vec<String> = (0..d.len())
                    .filter(|&p| below[p])
                    .map(|p| {
                        let speed = -(ahead[p] - behind[p]) / (2.0 * RATE_STEP);
                        format!(
                            "{}x{} d {:.3} v {:+.3}",
                            p / h_count,
                            p % h_count,
                            d[p],
                            speed
                        )
                    })
                    .collect();
                println!("t {t:.3} status {status} {}", pairs.join(" | "));
            }
            if closing > CLOSING_SPEED_LIMIT {
                report.closing += 1;
                report.worst_closing_speed = report.worst_closing_speed.max(closing);
            } else if on_entry > CLOSING_SPEED_LIMIT {
                report.closing_on_entry += 1;
            }
        }
        below_before = below;
        normals_before = normals;
        count_limits(&mut report, robot, &q, &dq);
        report.non_finite += usize::from(!finite);
        report.invalid_input += usize::from(status == 4);
        report.no_feasible += usize::from(status == 3);
        let task_ok = task_ok(&mut wired, robot, scenario, &q, t, &mut goals_at_leave);
        records.push(StepRecord { status, task_ok });
        previous = Some(avoidable::SampleStart { q, dq, dt });
        wired
            .plant
            .set(&wired.plant_u.clone(), &u.as_slice()[..n], Phase::Running);
        wired.do_step(t, dt);
        report.steps += 1;
    }
    report.resume_time = resume_time(&records, scenario.track.left_at, dt);
    wired.trace.write(subject.name(), sampling);
    report
}

/// `CLOSED_LOOP_TRACE=<file>`: one line per run (robot, dt, step, digest of the first step's
/// inputs, digest of every step's inputs and outputs, bit for bit) appended to the file, so
/// two builds of the controller can be compared on every closed loop the tests run (sort the
/// file first: runs finish in any order).
#[derive(Default)]
struct OutputTrace {
    first: Option<u64>,
    digest: u64,
    steps: usize,
}

impl OutputTrace {
    fn mix(hash: u64, bits: u64) -> u64 {
        (hash ^ bits).wrapping_mul(0x0000_0100_0000_01b3)
    }

    fn record(&mut self, vectors: &[&JointVector], scalars: &[f64], status: i32) {
        let mut hash = 0xcbf2_9ce4_8422_2325;
        for x in vectors.iter().flat_map(|v| v.iter()).chain(scalars) {
            hash = Self::mix(hash, x.to_bits());
        }
        hash = Self::mix(hash, status as u64);
        self.first.get_or_insert(hash);
        self.digest = Self::mix(self.digest.rotate_left(7), hash);
        self.steps += 1;
    }

    fn write(&self, robot: &str, sampling: Sampling) {
        let Some(path) = std::env::var_os("CLOSED_LOOP_TRACE") else {
            return;
        };
        use std::io::Write;
        let line = format!(
            "{robot} dt={} step={} first={:016x} steps={} digest={:016x}\n",
            sampling.dt,
            sampling.step,
            self.first.unwrap_or(0),
            self.steps,
            self.digest
        );
        let mut file = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(path)
            .expect("trace file opens");
        file.write_all(line.as_bytes()).expect("trace written");
    }
}

/// The gradient over `q` of the distance of each pair in `pairs` (central differences of
/// the referee's distances), the human held.
fn distance_gradients(
    robot: &Robot,
    q: &JointVector,
    human: &[([f64; 3], [f64; 3], f64)],
    pairs: &[usize],
) -> Vec<JointVector> {
    let mut gradients = vec![JointVector::zeros(); pairs.len()];
    for j in 0..robot.dof() {
        let mut step = JointVector::zeros();
        step[j] = RATE_STEP;
        let ahead = pair_distances(&robot_capsules(robot, &(q + step)), human);
        let behind = pair_distances(&robot_capsules(robot, &(q - step)), human);
        for (g, &p) in gradients.iter_mut().zip(pairs) {
            g[j] = (ahead[p] - behind[p]) / (2.0 * RATE_STEP);
        }
    }
    gradients
}

/// Baseline output (or the test's own PD) for the current state.
fn compute_u_ref(
    wired: &mut Loop,
    robot: &Robot,
    task: &Task,
    q: &JointVector,
    dq: &JointVector,
) -> JointVector {
    let n = robot.dof();
    let (bq, bdq, bu) = (
        wired.base_q.clone(),
        wired.base_dq.clone(),
        wired.base_u_ref.clone(),
    );
    wired.baseline.set(&bq, &q.as_slice()[..n], Phase::Running);
    wired
        .baseline
        .set(&bdq, &dq.as_slice()[..n], Phase::Running);
    let mut u_ref = JointVector::zeros();
    wired.baseline.get(&bu, &mut u_ref.as_mut_slice()[..n]);
    match task {
        Task::Baseline => u_ref,
        Task::JointPd(target) => joint_pd(robot, target, q, dq),
    }
}

/// Feed the controller; its control, status and whether every output was finite.
fn control(
    wired: &mut Loop,
    q: &JointVector,
    dq: &JointVector,
    u_ref: &JointVector,
    motion: &[CapsuleMotion],
    n: usize,
) -> (JointVector, i32, bool) {
    let c = &mut wired.controller;
    c.set(&wired.q, &q.as_slice()[..n], Phase::Running);
    c.set(&wired.dq, &dq.as_slice()[..n], Phase::Running);
    c.set(&wired.u_ref, &u_ref.as_slice()[..n], Phase::Running);
    for (m, vrs) in motion.iter().zip(&wired.human) {
        for (v, value) in vrs.iter().zip([m.a, m.b, m.va, m.vb]) {
            c.set(v, value.as_slice(), Phase::Running);
        }
    }
    let mut u = JointVector::zeros();
    c.get(&wired.u, &mut u.as_mut_slice()[..n]);
    let mut scalars = [0.0; 3];
    c.get(&wired.scalars, &mut scalars);
    let status = c.model.get_integer(wired.status).expect("status");
    let finite = u.iter().chain(scalars.iter()).all(|x| x.is_finite());
    wired.trace.record(&[q, dq, u_ref, &u], &scalars, status);
    // A non-finite control would poison the plant; the referee has counted it already.
    if !finite {
        u = JointVector::zeros();
    }
    (u, status, finite)
}

fn count_limits(report: &mut RunReport, robot: &Robot, q: &JointVector, dq: &JointVector) {
    let (q_min, q_max, dq_max) = (robot.q_min(), robot.q_max(), robot.dq_max());
    let over = (0..robot.dof())
        .map(|j| (q_min[j] - q[j]).max(q[j] - q_max[j]))
        .fold(f64::NEG_INFINITY, f64::max);
    if over > LIMIT_TOLERANCE {
        report.position_excursions += 1;
        report.worst_position_excursion = report.worst_position_excursion.max(over);
    }
    let slack = match robot.input_kind() {
        InputKind::Acceleration => 0.0,
        InputKind::Torque => TORQUE_SPEED_TOLERANCE,
    };
    let too_fast = (0..robot.dof())
        .map(|j| dq[j].abs() - dq_max[j] * (1.0 + slack))
        .fold(f64::NEG_INFINITY, f64::max);
    if too_fast > LIMIT_TOLERANCE {
        report.speed_excursions += 1;
        report.worst_speed_excursion = report.worst_speed_excursion.max(too_fast);
    }
}

/// Whether the task error is back under its threshold at time `t`.
fn task_ok(
    wired: &mut Loop,
    robot: &Robot,
    scenario: &Scenario,
    q: &JointVector,
    t: f64,
    goals_at_leave: &mut Option<i32>,
) -> bool {
    match (&scenario.task, robot.input_kind()) {
        (Task::JointPd(target), _) => {
            (0..robot.dof()).all(|j| (q[j] - target[j]).abs() < JOINT_ERROR_RESUMED)
        }
        (Task::Baseline, InputKind::Acceleration) => {
            let error = wired.baseline.model.get_real(wired.task_progress).unwrap();
            error < TRACKING_ERROR_RESUMED
        }
        // Goal seeking: back on task once a goal has been reached after the human left.
        (Task::Baseline, InputKind::Torque) => {
            let index = wired
                .baseline
                .model
                .get_integer(wired.task_progress)
                .unwrap();
            if t < scenario.track.left_at {
                return false;
            }
            let at_leave = *goals_at_leave.get_or_insert(index);
            index > at_leave
        }
    }
}

/// Time (s) from `left_at` to the first step from which, for [`RESUME_HOLD`], the status is 0
/// and the task error small (for goal seeking: a goal has been reached since the human left).
fn resume_time(records: &[StepRecord], left_at: f64, dt: f64) -> Option<f64> {
    let hold = (RESUME_HOLD / dt).round() as usize;
    let first = (left_at / dt).ceil() as usize;
    (first..records.len().saturating_sub(hold))
        .find(|&k| {
            records[k..=k + hold]
                .iter()
                .all(|r| r.status == 0 && r.task_ok)
        })
        .map(|k| k as f64 * dt - left_at)
}
