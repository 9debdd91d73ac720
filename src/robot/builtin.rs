//! The robot descriptions shipped with the library (`robots/*.json`).

/// Names of the built-in robots.
pub const BUILTIN_NAMES: [&str; 2] = ["m16ib", "planar2"];

/// JSON text of the built-in robot `name`, if there is one.
pub fn builtin_json(name: &str) -> Option<&'static str> {
    match name {
        "m16ib" => Some(include_str!("../../robots/m16ib.json")),
        "planar2" => Some(include_str!("../../robots/planar2.json")),
        _ => None,
    }
}
