//! `terminalsAndIcons/terminalsAndIcons.xml` of an FMI 3.0 FMU: the variables that are wired
//! together, grouped so that a tool can connect a human source to a controller, or a plant to
//! a controller and a baseline, in one step.
//!
//! Terminals use the `bus` matching rule: members connect by member name (`a`, `b`, `va`,
//! `vb`, `q`, `dq`), and a terminal may have members the other lacks (the controller's
//! `radius` and `dmin` are its own parameters). An FMI 3.0 terminal member names a whole
//! variable, never a slice of an array, so the controller's terminal of human `h` names the
//! `[humans, capsules, 3]` arrays and says in its description that human `h` is the slice
//! `[h, :, :]`.

use std::fmt::Write as _;

use super::array_table::ArrayTable;
use super::description_common::escape;
use super::variables::Start;

/// Member names and the variables they stand for in a human terminal.
const HUMAN_MEMBERS: [(&str, &str); 6] = [
    ("a", "human_a"),
    ("b", "human_b"),
    ("va", "human_va"),
    ("vb", "human_vb"),
    ("radius", "human_radius"),
    ("dmin", "human_dmin"),
];
/// Member names and the variables they stand for in the robot state terminal.
const ROBOT_MEMBERS: [(&str, &str); 2] = [("q", "q"), ("dq", "dq")];

/// One terminal: name, description and its (member name, variable name) pairs.
struct Terminal {
    name: String,
    description: String,
    members: Vec<(&'static str, &'static str)>,
}

/// The terminalsAndIcons.xml of an FMU whose FMI 3.0 variables are `table`.
pub fn terminals_xml(table: &ArrayTable) -> String {
    let mut xml = String::from(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiTerminalsAndIcons fmiVersion=\"3.0\">\n  <Terminals>\n",
    );
    for terminal in terminals(table) {
        let _ = writeln!(
            xml,
            "    <Terminal name=\"{}\" matchingRule=\"bus\" description=\"{}\">",
            escape(&terminal.name),
            escape(&terminal.description)
        );
        for (member, variable) in terminal.members {
            let _ = writeln!(
                xml,
                "      <TerminalMemberVariable variableName=\"{variable}\" memberName=\"{member}\" variableKind=\"signal\"/>"
            );
        }
        xml.push_str("    </Terminal>\n");
    }
    xml.push_str("  </Terminals>\n</fmiTerminalsAndIcons>\n");
    xml
}

/// The terminals of a model: one per human (or one `human` for a human source), then
/// `robot_state`; a group none of whose variables the model has is left out.
fn terminals(table: &ArrayTable) -> Vec<Terminal> {
    let present = |members: &[(&'static str, &'static str)]| -> Vec<_> {
        members
            .iter()
            .copied()
            .filter(|(_, name)| table.by_name(name).is_some())
            .collect()
    };
    let mut terminals = Vec::new();
    let human = present(&HUMAN_MEMBERS);
    match humans(table) {
        Some(count) if !human.is_empty() => {
            for h in 1..=count {
                terminals.push(Terminal {
                    name: format!("human{h}"),
                    description: format!(
                        "human {h} of the humans = {count} the FMU is sized for: the slice \
                         [{h}, :, :] of each member array (its capsules, then x, y, z)"
                    ),
                    members: human.clone(),
                });
            }
        }
        _ if !human.is_empty() => terminals.push(Terminal {
            name: "human".into(),
            description: "the human's capsules: each member is [capsule, x y z]".into(),
            members: human,
        }),
        _ => {}
    }
    let robot = present(&ROBOT_MEMBERS);
    if !robot.is_empty() {
        terminals.push(Terminal {
            name: "robot_state".into(),
            description: "joint positions q and speeds dq of the robot".into(),
            members: robot,
        });
    }
    terminals
}

/// The start value of the structural parameter `humans`, if the model has it.
fn humans(table: &ArrayTable) -> Option<i64> {
    match table.by_name("humans")?.start.first()? {
        Start::Integer(Some(n)) => Some(i64::from(*n)),
        _ => None,
    }
}
