//! The FMI 3.0 view of the models (`ArrayModel`): arrays over the FMI 2.0 scalars, the
//! structural parameter `humans` and the input clock `sample`, against the FMI 2.0 models and
//! a brute-force distance.

use corobot_safety::geometry::capsule_distance;
use corobot_safety::human::{
    body10_motion, CapsuleMotion, HumanDescription, HumanPose, HumanPoseRate,
};
use corobot_safety::models::array_model::{ArrayModel, Mode};
use corobot_safety::models::array_table::{ArrayType, Dimension, HUMANS_VR, SAMPLE_VR};
use corobot_safety::models::variables::ScalarType;
use corobot_safety::models::{builtin_configs, FmuConfig, FmuModel, ModelError, Phase};
use corobot_safety::packaging::multi_human_configs;
use corobot_safety::robot::Robot;
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

fn config(identifier: &str) -> FmuConfig {
    builtin_configs()
        .into_iter()
        .find(|c| c.model_identifier() == identifier)
        .unwrap_or_else(|| panic!("no built-in {identifier}"))
}

fn vr3(model: &ArrayModel, name: &str) -> u32 {
    model
        .table()
        .by_name(name)
        .unwrap_or_else(|| panic!("no array {name}"))
        .value_reference
}

fn vr2(model: &dyn FmuModel, name: &str) -> u32 {
    model
        .variables()
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .value_reference
}

/// The 1-based indices written in a structured name, `human[3].a[2]` -> [3, 2].
fn indices(name: &str) -> Vec<usize> {
    name.split('[')
        .skip(1)
        .map(|part| part.split(']').next().unwrap().parse().unwrap())
        .collect()
}

#[test]
fn every_scalar_is_one_element_of_one_array_in_row_major_order() {
    for config in builtin_configs() {
        for humans in [1, 3] {
            let mut model = ArrayModel::new(config.clone()).unwrap();
            let scalar = config.build().unwrap();
            if model.table().by_name("humans").is_some() {
                model
                    .set_uint64(&[HUMANS_VR], &[humans], Mode::Instantiated)
                    .unwrap();
            } else if humans > 1 {
                continue;
            }
            let scalars: Vec<_> = match humans {
                1 => scalar.variables().to_vec(),
                _ => multi_human_configs(std::slice::from_ref(&config), humans as usize)[0]
                    .build()
                    .unwrap()
                    .variables()
                    .to_vec(),
            };
            let mut seen = vec![0usize; scalars.len()];
            for array in model.variables().iter().filter(|a| !a.elements.is_empty()) {
                let mut previous: Option<Vec<usize>> = None;
                for &e in &array.elements {
                    let ty = match array.ty {
                        ArrayType::Float64 => ScalarType::Real,
                        ArrayType::Boolean => ScalarType::Boolean,
                        ArrayType::String => ScalarType::String,
                        _ => ScalarType::Integer,
                    };
                    let (at, s) = scalars
                        .iter()
                        .enumerate()
                        .find(|(_, s)| s.scalar_type() == ty && s.value_reference == e)
                        .unwrap();
                    seen[at] += 1;
                    let stripped: String = s
                        .name
                        .split('[')
                        .map(|p| p.rsplit(']').next().unwrap())
                        .collect();
                    assert_eq!(stripped.replace('.', "_"), array.name, "{}", s.name);
                    let here = indices(&s.name);
                    if let Some(previous) = previous {
                        assert!(previous < here, "{} after {previous:?}", s.name);
                    }
                    previous = Some(here);
                }
                let per_dim: u64 = array
                    .dimensions
                    .iter()
                    .map(|d| match d {
                        Dimension::Fixed(n) => *n,
                        Dimension::Humans => humans,
                    })
                    .product();
                assert_eq!(per_dim as usize, array.elements.len(), "{}", array.name);
            }
            assert!(
                seen.iter().all(|&n| n == 1),
                "{}: {seen:?}",
                config.model_identifier()
            );
        }
    }
}

#[test]
fn capsule_arrays_of_the_controller_are_humans_by_capsules_by_xyz() {
    let model = ArrayModel::new(config("SafetyController_m16ib")).unwrap();
    let a = model.table().by_name("human_a").unwrap();
    let expected = [Dimension::Humans, Dimension::Fixed(10), Dimension::Fixed(3)];
    assert_eq!(a.dimensions, expected);
    let radius = model.table().by_name("human_radius").unwrap();
    assert_eq!(radius.dimensions, [Dimension::Humans, Dimension::Fixed(10)]);
    assert_eq!(
        model.table().by_name("q").unwrap().dimensions,
        [Dimension::Fixed(6)]
    );
    let human = ArrayModel::new(config("Human_body10")).unwrap();
    let a = human.table().by_name("human_a").unwrap();
    assert_eq!(a.dimensions, [Dimension::Fixed(10), Dimension::Fixed(3)]);
    assert!(human.table().by_name("humans").is_none());
}

/// Random walkers and arm states: `d` and the critical human capsule of one FMI 3.0
/// controller sized by `humans` against a brute force over every capsule pair.
#[test]
fn humans_1_2_5_10_from_one_fmu_match_a_brute_force_distance() {
    let robot = Robot::builtin("m16ib").unwrap();
    let body = HumanDescription::body10();
    let mut rng = StdRng::seed_from_u64(31);
    for humans in [1u64, 2, 5, 10] {
        let mut model = ArrayModel::new(config("SafetyController_m16ib")).unwrap();
        model
            .set_uint64(&[HUMANS_VR], &[humans], Mode::Configuration)
            .unwrap();
        model.exit_initialization(0.0, false).unwrap();
        for _ in 0..40 {
            let mut q = robot.home();
            for j in 0..robot.dof() {
                q[j] = rng.gen_range(robot.q_min()[j]..robot.q_max()[j]);
            }
            let q_values = &q.as_slice()[..robot.dof()];
            model
                .set_float64(&[vr3(&model, "q")], q_values, Mode::Step)
                .unwrap();
            let capsules = random_walkers(&mut rng, humans as usize);
            set_capsules(&mut model, &capsules);
            let kin = robot.forward_kinematics(&q);
            let mut best = (f64::INFINITY, 0);
            for r in 0..robot.capsule_count() {
                let arm = robot.capsule_world(&kin, r);
                for (i, m) in capsules.iter().enumerate() {
                    let d =
                        capsule_distance(&arm, &m.capsule(body.capsules[i % 10].radius)).distance;
                    if d < best.0 {
                        best = (d, i + 1);
                    }
                }
            }
            let mut d = [0.0];
            model.get_float64(&[vr3(&model, "d")], &mut d).unwrap();
            let mut critical = [0];
            model
                .get_int32(&[vr3(&model, "critical_human")], &mut critical)
                .unwrap();
            assert_eq!(d[0], best.0, "humans = {humans}");
            assert_eq!(critical[0] as usize, best.1, "humans = {humans}");
        }
    }
}

fn random_walkers(rng: &mut StdRng, humans: usize) -> Vec<CapsuleMotion> {
    let mut capsules = Vec::new();
    for _ in 0..humans {
        let pose = HumanPose {
            x: rng.gen_range(-2.5..2.5),
            y: rng.gen_range(-2.5..2.5),
            yaw: rng.gen_range(-3.0..3.0),
            arm_reach: rng.gen_range(0.0..1.0),
        };
        let rate = HumanPoseRate {
            x: rng.gen_range(-1.0..1.0),
            y: rng.gen_range(-1.0..1.0),
            yaw: 0.0,
            arm_reach: 0.0,
        };
        capsules.extend(body10_motion(&pose, &rate));
    }
    capsules
}

fn set_capsules(model: &mut ArrayModel, capsules: &[CapsuleMotion]) {
    for (name, pick) in [
        ("human_a", 0usize),
        ("human_b", 1),
        ("human_va", 2),
        ("human_vb", 3),
    ] {
        let values: Vec<f64> = capsules
            .iter()
            .flat_map(|m| {
                [m.a, m.b, m.va, m.vb][pick]
                    .iter()
                    .copied()
                    .collect::<Vec<_>>()
            })
            .collect();
        model
            .set_float64(&[vr3(model, name)], &values, Mode::Step)
            .unwrap();
    }
}

/// Outputs of the FMI 3.0 controller with `humans` = 2 and of the FMI 2.0 `_h2` controller,
/// stepped side by side with the same random inputs: bit for bit equal.
#[test]
fn two_humans_equal_the_fmi2_h2_controller_bit_for_bit() {
    let mut rng = StdRng::seed_from_u64(7);
    let mut arrays = ArrayModel::new(config("SafetyController_m16ib")).unwrap();
    arrays
        .set_uint64(&[HUMANS_VR], &[2], Mode::Instantiated)
        .unwrap();
    let mut scalars = multi_human_configs(&[config("SafetyController_m16ib")], 2)[0]
        .build()
        .unwrap();
    arrays.exit_initialization(0.0, false).unwrap();
    scalars.exit_initialization(0.0).unwrap();
    let robot = Robot::builtin("m16ib").unwrap();
    for step in 0..60 {
        let q: Vec<f64> = (0..6)
            .map(|j| 0.3 * robot.q_max()[j] * ((step + j) as f64 * 0.1).sin())
            .collect();
        let dq: Vec<f64> = (0..6).map(|_| rng.gen_range(-0.5..0.5)).collect();
        let u_ref: Vec<f64> = (0..6).map(|_| rng.gen_range(-2.0..2.0)).collect();
        let capsules = random_walkers(&mut rng, 2);
        for (name, values) in [("q", &q), ("dq", &dq), ("u_ref", &u_ref)] {
            arrays
                .set_float64(&[vr3(&arrays, name)], values, Mode::Step)
                .unwrap();
            for (j, v) in values.iter().enumerate() {
                let vr = vr2(&*scalars, &format!("{name}[{}]", j + 1));
                scalars.set_real(vr, *v, Phase::Running).unwrap();
            }
        }
        set_capsules(&mut arrays, &capsules);
        for (i, m) in capsules.iter().enumerate() {
            for (signal, v) in [("a", m.a), ("b", m.b), ("va", m.va), ("vb", m.vb)] {
                for k in 0..3 {
                    let vr = vr2(&*scalars, &format!("human[{}].{signal}[{}]", i + 1, k + 1));
                    scalars.set_real(vr, v[k], Phase::Running).unwrap();
                }
            }
        }
        let mut u = [0.0; 6];
        arrays.get_float64(&[vr3(&arrays, "u")], &mut u).unwrap();
        for (j, uj) in u.iter().enumerate() {
            let expected = scalars
                .get_real(vr2(&*scalars, &format!("u[{}]", j + 1)))
                .unwrap();
            assert_eq!(uj.to_bits(), expected.to_bits(), "step {step} u[{}]", j + 1);
        }
        let mut status = [0i64];
        arrays
            .get_int64(&[vr3(&arrays, "status")], &mut status)
            .unwrap();
        assert_eq!(
            status[0],
            scalars.get_integer(vr2(&*scalars, "status")).unwrap() as i64
        );
        arrays.do_step(step as f64 * 0.05, 0.05).unwrap();
        scalars.do_step(step as f64 * 0.05, 0.05).unwrap();
    }
}

#[test]
fn values_set_before_humans_changes_are_kept() {
    let mut model = ArrayModel::new(config("SafetyController_m16ib")).unwrap();
    model
        .set_float64(&[vr3(&model, "dmin")], &[0.21], Mode::Instantiated)
        .unwrap();
    model
        .set_int64(&[vr3(&model, "method")], &[3], Mode::Instantiated)
        .unwrap();
    model
        .set_uint64(&[HUMANS_VR], &[3], Mode::Configuration)
        .unwrap();
    let mut dmin = [0.0];
    model
        .get_float64(&[vr3(&model, "dmin")], &mut dmin)
        .unwrap();
    assert_eq!(dmin[0], 0.21);
    let mut method = [0];
    model
        .get_int64(&[vr3(&model, "method")], &mut method)
        .unwrap();
    assert_eq!(method[0], 3);
    let mut radius = vec![0.0; 30];
    model
        .get_float64(&[vr3(&model, "human_radius")], &mut radius)
        .unwrap();
    let body = HumanDescription::body10();
    for (i, r) in radius.iter().enumerate() {
        assert_eq!(*r, body.capsules[i % 10].radius);
    }
}

/// Found by the FMI 3.0 fuzzer: `fmi3SetUInt64` of `humans` twice, `[7, 0]`, answered Error
/// and left the controller resized for 7 humans.
#[test]
fn a_humans_list_with_a_bad_value_is_refused_and_changes_nothing() {
    let mut model = ArrayModel::new(config("SafetyController_m16ib")).unwrap();
    for (values, mode) in [
        (&[7, 0][..], Mode::Configuration),
        (&[2, 17], Mode::Instantiated),
        (&[3, u64::MAX], Mode::Configuration),
    ] {
        let humans = vec![HUMANS_VR; values.len()];
        assert!(
            model.set_uint64(&humans, values, mode).is_err(),
            "{values:?}"
        );
        assert_eq!(model.humans(), 1, "{values:?}");
    }
    // The capsule arrays are still one human's 10 capsules.
    let mut a = vec![0.0; 30];
    model
        .get_float64(&[vr3(&model, "human_a")], &mut a)
        .unwrap();
    model
        .set_uint64(&[HUMANS_VR, HUMANS_VR], &[4, 2], Mode::Configuration)
        .unwrap();
    assert_eq!(model.humans(), 2, "the last value of a list is the one set");
}

#[test]
fn a_value_count_that_does_not_match_the_arrays_is_refused_naming_both() {
    let mut model = ArrayModel::new(config("SafetyController_m16ib")).unwrap();
    let q = vr3(&model, "q");
    let err = model
        .set_float64(&[q], &[0.0; 5], Mode::Instantiated)
        .unwrap_err();
    let text = err.to_string();
    assert!(
        text.contains("nValues = 5") && text.contains("6 values"),
        "{text}"
    );
    let mut out = [0.0; 7];
    assert!(model.get_float64(&[q], &mut out).is_err());
    let err = model
        .set_int32(&[q], &[0; 6], Mode::Instantiated)
        .unwrap_err();
    assert!(err.to_string().contains("not a Int32"), "{err}");
    assert!(matches!(
        model.set_uint64(&[HUMANS_VR], &[0], Mode::Instantiated),
        Err(ModelError::InvalidValue { .. })
    ));
    model.exit_initialization(0.0, false).unwrap();
    let err = model
        .set_uint64(&[HUMANS_VR], &[2], Mode::Step)
        .unwrap_err();
    assert!(err.to_string().contains("structural"), "{err}");
}

/// With event mode, `sample` decides: outputs follow the inputs only at a tick and are held
/// between ticks; ticking at every step gives exactly the unclocked run.
#[test]
fn clock_ticks_decide_the_samples_and_hold_the_outputs() {
    let mut clocked = ArrayModel::new(config("SafetyController_planar2")).unwrap();
    let mut plain = ArrayModel::new(config("SafetyController_planar2")).unwrap();
    clocked.exit_initialization(0.0, true).unwrap();
    plain.exit_initialization(0.0, false).unwrap();
    let mut interval = [0.0];
    let mut qualifier = [0];
    clocked
        .get_interval_decimal(&[SAMPLE_VR], &mut interval, &mut qualifier)
        .unwrap();
    assert_eq!(qualifier[0], 2);
    let mut dt = [0.0];
    plain.get_float64(&[vr3(&plain, "dt")], &mut dt).unwrap();
    assert_eq!(interval[0], dt[0]);
    clocked
        .get_interval_decimal(&[SAMPLE_VR], &mut interval, &mut qualifier)
        .unwrap();
    assert_eq!(qualifier[0], 1);
    let h = interval[0];
    for step in 0..30 {
        let t = step as f64 * h;
        let x = 1.2 - 0.03 * step as f64;
        for model in [&mut clocked, &mut plain] {
            let a = vr3(model, "human_a");
            model.set_float64(&[a], &[x, 0.4, 0.0], Mode::Step).unwrap();
            let b = vr3(model, "human_b");
            model.set_float64(&[b], &[x, 0.4, 0.0], Mode::Step).unwrap();
            let va = vr3(model, "human_va");
            model
                .set_float64(&[va], &[-0.6, 0.0, 0.0], Mode::Step)
                .unwrap();
            model
                .set_float64(&[vr3(model, "human_vb")], &[-0.6, 0.0, 0.0], Mode::Step)
                .unwrap();
            let u_ref = vr3(model, "u_ref");
            model
                .set_float64(&[u_ref], &[30.0, 10.0], Mode::Step)
                .unwrap();
        }
        let mut held = [0.0; 2];
        clocked
            .get_float64(&[vr3(&clocked, "u")], &mut held)
            .unwrap();
        clocked.enter_event_mode();
        clocked
            .set_clock(&[SAMPLE_VR], &[true], Mode::Event)
            .unwrap();
        let mut ticked = [0.0; 2];
        clocked
            .get_float64(&[vr3(&clocked, "u")], &mut ticked)
            .unwrap();
        clocked.enter_step_mode();
        let mut expected = [0.0; 2];
        plain
            .get_float64(&[vr3(&plain, "u")], &mut expected)
            .unwrap();
        assert_eq!(ticked, expected, "step {step}");
        if step > 0 && held != ticked {
            // The held value is the last tick's, not one computed for the new inputs.
            let mut again = [0.0; 2];
            clocked
                .get_float64(&[vr3(&clocked, "u")], &mut again)
                .unwrap();
            assert_eq!(again, ticked);
        }
        clocked.do_step(t, h).unwrap();
        plain.do_step(t, h).unwrap();
    }
    let err = clocked
        .set_clock(&[SAMPLE_VR], &[true], Mode::Step)
        .unwrap_err();
    assert!(err.to_string().contains("event mode"), "{err}");
}

#[test]
fn between_ticks_new_inputs_do_not_reach_the_clocked_outputs() {
    let mut clocked = ArrayModel::new(config("SafetyController_planar2")).unwrap();
    let mut plain = ArrayModel::new(config("SafetyController_planar2")).unwrap();
    clocked.exit_initialization(0.0, true).unwrap();
    plain.exit_initialization(0.0, false).unwrap();
    let (u, u_ref) = (vr3(&plain, "u"), vr3(&plain, "u_ref"));
    let output = |model: &mut ArrayModel| {
        let mut out = [0.0; 2];
        model.get_float64(&[u], &mut out).unwrap();
        out
    };
    let at_initialization = output(&mut plain);
    for model in [&mut clocked, &mut plain] {
        model
            .set_float64(&[u_ref], &[40.0, -20.0], Mode::Step)
            .unwrap();
    }
    assert_ne!(output(&mut plain), at_initialization);
    assert_eq!(
        output(&mut clocked),
        at_initialization,
        "held from initialization"
    );
    clocked.enter_event_mode();
    clocked
        .set_clock(&[SAMPLE_VR], &[true], Mode::Event)
        .unwrap();
    assert_eq!(
        output(&mut clocked),
        output(&mut plain),
        "computed at the tick"
    );
    clocked.enter_step_mode();
    let at_tick = output(&mut plain);
    for model in [&mut clocked, &mut plain] {
        model
            .set_float64(&[u_ref], &[-35.0, 25.0], Mode::Step)
            .unwrap();
    }
    assert_ne!(output(&mut plain), at_tick);
    assert_eq!(output(&mut clocked), at_tick, "held until the next tick");
}

#[test]
fn state_saved_with_two_humans_restores_into_a_one_human_instance() {
    let mut model = ArrayModel::new(config("SafetyController_m16ib")).unwrap();
    model
        .set_uint64(&[HUMANS_VR], &[2], Mode::Instantiated)
        .unwrap();
    model.exit_initialization(0.0, false).unwrap();
    let mut rng = StdRng::seed_from_u64(3);
    let capsules = random_walkers(&mut rng, 2);
    set_capsules(&mut model, &capsules);
    model.do_step(0.0, 0.05).unwrap();
    let bytes = model.save_state();
    let mut u = [0.0; 6];
    model.get_float64(&[vr3(&model, "u")], &mut u).unwrap();
    let mut other = ArrayModel::new(config("SafetyController_m16ib")).unwrap();
    other.load_state(&bytes).unwrap();
    assert_eq!(other.humans(), 2);
    let mut restored = [0.0; 6];
    other
        .get_float64(&[vr3(&other, "u")], &mut restored)
        .unwrap();
    assert_eq!(u, restored);
    assert!(other.load_state(&bytes[..bytes.len() / 2]).is_err());
    assert_eq!(other.humans(), 2, "a refused state changes nothing");
}

#[test]
fn configuration_mode_sets_only_the_structural_parameter() {
    let mut model = ArrayModel::new(config("SafetyController_planar2")).unwrap();
    let q = vr3(&model, "q");
    let err = model
        .set_float64(&[q], &[0.1, 0.2], Mode::Configuration)
        .unwrap_err();
    assert!(err.to_string().contains("configuration mode"), "{err}");
    let method = vr3(&model, "method");
    assert!(model
        .set_int64(&[method], &[3], Mode::Configuration)
        .is_err());
    model
        .set_uint64(&[HUMANS_VR], &[2], Mode::Configuration)
        .unwrap();
    model
        .set_float64(&[q], &[0.1, 0.2], Mode::Instantiated)
        .unwrap();
}
