//! `documentation/index.html` of an FMU, generated from its variable table: what the model
//! does, every variable (causality, variability, type or enumeration with its items, unit,
//! start, bounds, meaning), the output semantics, the fault behaviour and how to wire it.

mod fmi3;
mod methods;

pub use fmi3::index_html3;

use std::fmt::Write as _;

use crate::models::description::{causality_name, escape, variability_name};
use crate::models::enumerations::{Coded, EnumerationType};
use crate::models::plant::{MAX_INTERNAL_STEP, MAX_INTERNAL_STEPS};
use crate::models::{Causality, FmuConfig, ModelKind, Start, Variable};
use crate::robot::{InputKind, Robot};
use crate::safety::{braking_limits, InputLimits, Status, VelocitySource};

/// The complete HTML page of one FMU. `platforms` are the `binaries/` directories it carries.
pub fn index_html(config: &FmuConfig, variables: &[Variable], platforms: &[&str]) -> String {
    let id = config.model_identifier();
    let mut html = page_start(config, 512 * variables.len() + 8192);
    let binaries = platforms
        .iter()
        .map(|p| format!("<code>binaries/{p}/{id}</code>"))
        .collect::<Vec<_>>()
        .join(", ");
    section(
        &mut html,
        "Platforms",
        &format!(
            "<p>FMI 2.0 co-simulation; binaries: {binaries}. Each exports only the \
             <code>fmi2*</code> functions. Several instances may live in one process and in \
             different threads; FMU state can be got, set and serialized.</p>"
        ),
    );
    html.push_str("<h2>Variables</h2>\n");
    variable_table(&mut html, variables);
    html.push_str("</body>\n</html>\n");
    html
}

/// The page up to its platform and variable sections, which differ between FMI 2.0 and 3.0:
/// title, what the model does, wiring, output semantics, faults and (controllers) methods.
fn page_start(config: &FmuConfig, capacity: usize) -> String {
    let id = config.model_identifier();
    let mut html = String::with_capacity(capacity);
    let _ = write!(
        html,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <title>{id}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n<h1>{id}</h1>\n"
    );
    section(&mut html, "What it does", &purpose(config));
    section(&mut html, "How to wire it", &wiring(config));
    section(&mut html, "Output semantics", &output_semantics(config));
    section(&mut html, "Faults", &faults(config));
    if config.kind == ModelKind::SafetyController {
        section(&mut html, "Methods", &methods::methods_section());
    }
    html
}

const STYLE: &str = "body{font-family:sans-serif;max-width:70em;margin:2em auto;padding:0 1em}\
table{border-collapse:collapse}td,th{border:1px solid #bbb;padding:.2em .5em;text-align:left;\
vertical-align:top}th{background:#eee}code{white-space:nowrap}";

fn section(html: &mut String, title: &str, body: &str) {
    let _ = write!(html, "<h2>{title}</h2>\n{body}\n");
}

fn names(config: &FmuConfig) -> (String, String) {
    let robot = config.robot.as_ref().map_or("-", |r| r.name.as_str());
    let human = config.human.as_ref().map_or("-", |h| h.name.as_str());
    (escape(robot), escape(human))
}

fn torque_input(config: &FmuConfig) -> bool {
    config.robot.as_ref().map(|r| r.input) == Some(InputKind::Torque)
}

/// For a torque robot's controller: the speed limits it enforces and the decelerations its
/// joint limits count on (from the robot's limits as packaged).
fn braking_text(config: &FmuConfig) -> String {
    let Some(robot) = config.robot.clone().filter(|_| torque_input(config)) else {
        return String::new();
    };
    let Ok(robot) = Robot::new(robot) else {
        return String::new();
    };
    match braking_limits(&robot) {
        Ok(braking) => format!(
            "<p>Joint limits: every joint stays viable (it can always stop before its position \
             limits) with the torques at hand against gravity and the velocity-dependent \
             forces. At the packaged limits the controller enforces {}.</p>",
            escape(&braking.summary(robot.dof()))
        ),
        Err(_) => String::new(),
    }
}

fn purpose(config: &FmuConfig) -> String {
    let (robot, human) = names(config);
    match config.kind {
        ModelKind::SafetyController => {
            format!(
                "<p>The safe set algorithm of Liu &amp; Tomizuka (ICRA 2016) for robot \
             <code>{robot}</code> and human <code>{human}</code>. From the joint state \
             <code>q</code>, <code>dq</code>, the baseline control <code>u_ref</code> and the \
             human capsules it computes the safe control <code>u</code> closest to \
             <code>u_ref</code> (a QP weighted by {weight}) that keeps every robot-human \
             capsule pair's safety index decreasing once it is in the safe set's boundary \
             layer, within the input bounds and joint limits.</p>",
                weight = if torque_input(config) {
                    "the mass matrix <code>M(q)</code>"
                } else {
                    "the identity"
                }
            ) + &braking_text(config)
        }
        ModelKind::ArmPlant if torque_input(config) => format!(
            "<p>Rigid-body dynamics of robot <code>{robot}</code>: \
             <code>M(q) q'' + N(q, q') = u</code> (joint torques), integrated with RK4 in \
             internal steps of at most {step_ms} ms, at most {MAX_INTERNAL_STEPS} of them per \
             communication step (a longer step is refused).</p>",
            step_ms = MAX_INTERNAL_STEP * 1e3
        ),
        ModelKind::ArmPlant => format!(
            "<p>Joint double integrator of robot <code>{robot}</code>: <code>q'' = u</code> \
             (joint accelerations), discretised exactly over each communication step.</p>"
        ),
        ModelKind::Baseline => format!(
            "<p>The baseline (efficiency) controller of robot <code>{robot}</code>: the task \
             controller the safety controller modifies as little as possible. Its output \
             <code>u_ref</code> goes to the safety controller, not to the plant.</p>"
        ),
        ModelKind::Human => format!(
            "<p>Human motion source <code>{human}</code>: the capsule axes \
             <code>human[i].a</code>, <code>human[i].b</code> and their exact velocities, \
             following the motion chosen by the <code>scenario</code> parameter.</p>"
        ),
    }
}

fn wiring(config: &FmuConfig) -> String {
    let by_name = "<p>Connect signals of the same name. Indices are 1-based, world frame with \
                   z up, SI units.</p>";
    let links = match config.kind {
        ModelKind::SafetyController => {
            "<li><code>q[j]</code>, <code>dq[j]</code> &larr; ArmPlant</li>\
             <li><code>u_ref[j]</code> &larr; Baseline</li>\
             <li><code>human[i].a[k]</code>, <code>.b[k]</code>, <code>.va[k]</code>, \
             <code>.vb[k]</code> &larr; Human (or your own sensing)</li>\
             <li><code>u[j]</code> &rarr; ArmPlant</li>"
        }
        ModelKind::ArmPlant => {
            "<li><code>u[j]</code> &larr; SafetyController</li>\
             <li><code>q[j]</code>, <code>dq[j]</code> &rarr; Baseline and SafetyController</li>"
        }
        ModelKind::Baseline => {
            "<li><code>q[j]</code>, <code>dq[j]</code> &larr; ArmPlant</li>\
             <li><code>u_ref[j]</code> &rarr; SafetyController</li>"
        }
        ModelKind::Human => "<li><code>human[i].*</code> &rarr; SafetyController</li>",
    };
    format!(
        "{by_name}\n<ul>{links}</ul>\n<p>Step every FMU with the same communication step, the \
         <code>stepSize</code> of the default experiment (the safety controller's \
         <code>dt</code>). A Gauss-Seidel order ArmPlant, Human, Baseline, SafetyController \
         has no delay in the loop.</p>"
    )
}

fn output_semantics(config: &FmuConfig) -> String {
    let common = "<p>Outputs marked <em>feedthrough</em> below depend directly on the inputs \
                  listed in ModelStructure: after <code>fmi2SetReal</code> of the inputs, \
                  <code>fmi2GetReal</code> returns the outputs for exactly those inputs. \
                  <code>fmi2DoStep</code> commits the sample and advances time, so a Jacobi \
                  master, which reads outputs before it sets new inputs, sees one \
                  communication step of delay. Variable step sizes are accepted.</p>";
    let specific = match config.kind {
        ModelKind::SafetyController => format!(
            "<p><code>status</code>: {pass} pass-through (<code>u = u_ref</code>), {modified} \
             modified, {relaxed} modified with a relaxed margin, {no_feasible} no feasible safe \
             control (braking), {invalid} invalid input (braking). <code>critical_robot</code>, \
             <code>critical_human</code>: the 1-based capsules of the critical pair (smallest \
             <code>d / dmin</code>), 0 when there is none (status {invalid}). <code>d</code> is \
             the surface distance of that pair (negative: overlap), <code>phi</code> its safety \
             index, <code>active</code> whether <code>u</code> differs from <code>u_ref</code>. \
             The online predictor (<code>velocity_source</code> {estimated}) learns from each \
             committed step.</p>",
            pass = Status::PassThrough.code(),
            modified = Status::Modified.code(),
            relaxed = Status::Relaxed.code(),
            no_feasible = Status::NoFeasible.code(),
            invalid = Status::InvalidInput.code(),
            estimated = VelocitySource::Estimated.code(),
        ),
        ModelKind::ArmPlant => "<p><code>q</code>, <code>dq</code> are the state at the \
                                current communication point; they do not depend on the \
                                current <code>u</code>, which acts over the next step.</p>"
            .to_owned(),
        ModelKind::Baseline => {
            "<p><code>u_ref</code> is the baseline control for the current joint state.</p>"
                .to_owned()
        }
        ModelKind::Human => "<p>Capsule points and velocities at the current time.</p>".to_owned(),
    };
    format!("{common}\n{specific}")
}

fn faults(config: &FmuConfig) -> String {
    let common = "<p>Every FMI function checks its arguments and the call sequence and \
                  answers <code>fmi2Error</code> with a logged reason (category \
                  <code>logStatusError</code>), changing nothing. A model failure in \
                  <code>fmi2ExitInitializationMode</code> or <code>fmi2DoStep</code> puts the \
                  instance in the error state, from which <code>fmi2Reset</code> and \
                  <code>fmi2SetFMUstate</code> recover. An internal panic becomes \
                  <code>fmi2Fatal</code> and never crosses the C boundary. No NaN reaches an \
                  output.</p>";
    let specific = match config.kind {
        ModelKind::SafetyController => invalid_input_text(&InputLimits::CHECKED),
        _ => "<p>A non-finite input or parameter is refused with <code>fmi2Error</code> and \
              the reason logged.</p>"
            .to_owned(),
    };
    format!("{common}\n{specific}")
}

/// What the safety controller does with an input beyond `limits` or one it cannot meet.
fn invalid_input_text(limits: &InputLimits) -> String {
    format!(
        "<p>A NaN, infinite or physically impossible input (a joint more than {slack} rad \
         beyond its limit or faster than {speed} times its speed limit, a baseline control \
         beyond {u_ref} times its input bound, a human point farther than {position} m from \
         the origin or faster than {human_speed} m/s, a negative radius) is not used: the \
         controller brakes within the input bounds, answers <code>status</code> {invalid} \
         and logs the input and the reason once. A joint beyond its limit by less than that \
         is a plant that overshot: the control brings it back. When no control meets the \
         safety constraints the margin is relaxed (<code>status</code> {relaxed}), then only \
         the critical pair is kept; only when even that is impossible within the bounds does \
         it brake (<code>status</code> {no_feasible}). Interventions are logged in category \
         <code>logSafetyIntervention</code>.</p>",
        slack = limits.joint_range_slack,
        speed = limits.joint_speed_factor,
        u_ref = limits.u_ref_factor,
        position = limits.human_position,
        human_speed = limits.human_speed,
        invalid = Status::InvalidInput.code(),
        relaxed = Status::Relaxed.code(),
        no_feasible = Status::NoFeasible.code(),
    )
}

fn start_text(start: &Start) -> String {
    match start {
        Start::Real(Some(v)) => format!("{v:?}"),
        Start::Integer(Some(v)) => v.to_string(),
        Start::Boolean(Some(v)) => v.to_string(),
        Start::String(Some(v)) => format!("\"{}\"", escape(v)),
        _ => "-".into(),
    }
}

fn bounds_text(var: &Variable) -> String {
    let bound = |b: Option<f64>| b.map_or(String::new(), |b| format!("{b:?}"));
    match (var.min, var.max) {
        (None, None) => "-".into(),
        (lo, hi) => format!("[{}, {}]", bound(lo), bound(hi)),
    }
}

/// The items of an enumeration as a list: value, name, meaning (read with fmi2GetInteger).
fn enumeration_items(e: &EnumerationType) -> String {
    let items: String = e
        .items
        .iter()
        .map(|i| {
            format!(
                "<li>{} <code>{}</code>: {}</li>",
                i.value,
                escape(i.name),
                escape(i.description)
            )
        })
        .collect();
    format!("<ul>{items}</ul>")
}

/// One row per variable, in table order, with the inputs a feedthrough output depends on.
fn variable_table(html: &mut String, variables: &[Variable]) {
    html.push_str(
        "<table>\n<tr><th>name</th><th>causality</th><th>variability</th><th>type</th>\
         <th>unit</th><th>start</th><th>min, max</th><th>meaning</th></tr>\n",
    );
    for var in variables {
        let feedthrough = match &var.depends_on {
            Some(deps) if var.causality == Causality::Output && !deps.is_empty() => {
                " <em>(feedthrough)</em>"
            }
            _ => "",
        };
        let (type_name, items) = match var.declared_type {
            Some(e) => (e.name, enumeration_items(e)),
            None => (var.scalar_type().name(), String::new()),
        };
        let _ = writeln!(
            html,
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{type_name}</td><td>{}</td>\
             <td>{}</td><td>{}</td><td>{}{feedthrough}{items}</td></tr>",
            escape(&var.name),
            causality_name(var.causality),
            variability_name(var.variability),
            escape(var.unit.unwrap_or("-")),
            start_text(&var.start),
            bounds_text(var),
            escape(&var.description),
        );
    }
    html.push_str("</table>\n");
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Vec3;
    use crate::human::CapsuleMotion;
    use crate::models::builtin_configs;
    use crate::packaging::prepare;
    use crate::safety::{Controller, ControllerInputs, SafetySettings};

    /// The documentation of every builtin FMU of `kind`.
    fn pages(kind: ModelKind) -> Vec<String> {
        let pages: Vec<String> = builtin_configs()
            .into_iter()
            .filter(|c| c.kind == kind)
            .map(|c| {
                let fmu = prepare(c).unwrap();
                index_html(&fmu.config, &fmu.variables, &["linux64"])
            })
            .collect();
        assert!(!pages.is_empty(), "no builtin {kind:?}");
        pages
    }

    /// The statements a page makes of each input limit, from the limits the code checks.
    fn limit_statements(limits: &InputLimits) -> [String; 5] {
        [
            format!(
                "more than {} rad beyond its limit",
                limits.joint_range_slack
            ),
            format!(
                "faster than {} times its speed limit",
                limits.joint_speed_factor
            ),
            format!("beyond {} times its input bound", limits.u_ref_factor),
            format!("farther than {} m from the origin", limits.human_position),
            format!("faster than {} m/s", limits.human_speed),
        ]
    }

    #[test]
    fn the_controller_documentation_states_the_checked_input_limits() {
        let statements = limit_statements(&InputLimits::CHECKED);
        for page in pages(ModelKind::SafetyController) {
            for statement in &statements {
                assert!(page.contains(statement.as_str()), "{statement}");
            }
            assert!(!page.contains("pi beyond"), "a stale joint limit statement");
            let invalid = format!("<code>status</code> {}", Status::InvalidInput.code());
            assert!(page.contains(&invalid));
        }
    }

    #[test]
    fn the_torque_plant_documentation_states_its_internal_step() {
        let statement = format!(
            "internal steps of at most {} ms, at most {MAX_INTERNAL_STEPS} of them",
            MAX_INTERNAL_STEP * 1e3
        );
        let torque = pages(ModelKind::ArmPlant)
            .into_iter()
            .filter(|page| page.contains("Rigid-body dynamics"))
            .collect::<Vec<_>>();
        assert!(!torque.is_empty());
        for page in torque {
            assert!(page.contains(&statement), "{statement}");
        }
    }

    /// A change of the inputs that puts one of them at `scale` times its limit.
    type InputEdit<'a> = dyn Fn(&mut ControllerInputs, f64) + 'a;

    /// The documented limits are those the controller enforces: just inside each one the
    /// input is used, just beyond it the answer is status 4.
    #[test]
    fn the_documented_limits_are_where_inputs_become_invalid() {
        let limits = InputLimits::CHECKED;
        let robot = Robot::builtin("m16ib").unwrap();
        let settings = SafetySettings::new(vec![0.1], vec![0.2], robot.sample_time());
        let mut controller = Controller::new(robot.clone(), settings).unwrap();
        let far = CapsuleMotion {
            a: Vec3::new(20.0, 20.0, 0.0),
            b: Vec3::new(20.0, 20.0, 1.8),
            va: Vec3::zeros(),
            vb: Vec3::zeros(),
        };
        let mut at = |edit: &InputEdit<'_>, scale: f64| {
            let mut inputs = ControllerInputs::new(1);
            inputs.q = robot.home();
            inputs.human[0] = far;
            edit(&mut inputs, scale);
            controller.step(&inputs).status == Status::InvalidInput
        };
        let (q_max, dq_max, u_max) = (robot.q_max()[0], robot.dq_max()[0], robot.u_max()[0]);
        let edits: [(&str, &InputEdit<'_>); 5] = [
            ("q", &|i, s| i.q[0] = q_max + s * limits.joint_range_slack),
            ("dq", &|i, s| {
                i.dq[0] = s * limits.joint_speed_factor * dq_max
            }),
            ("u_ref", &|i, s| {
                i.u_ref[0] = s * limits.u_ref_factor * u_max
            }),
            ("human a", &|i, s| {
                i.human[0].a = Vec3::new(s * limits.human_position, 0.0, 0.0)
            }),
            ("human va", &|i, s| {
                i.human[0].va = Vec3::new(0.0, s * limits.human_speed, 0.0)
            }),
        ];
        for (what, edit) in edits {
            assert!(!at(edit, 0.999), "{what} just inside its limit is used");
            assert!(at(edit, 1.001), "{what} just beyond its limit is status 4");
        }
    }
}
