//! Unit names of the variable table as SI base-unit exponents, for the UnitDefinitions.

/// Exponents of the SI base units (kg, m, s, A, K, mol, cd, rad) and a factor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct BaseUnit {
    /// Exponent of each of [`BASE_NAMES`].
    pub exponents: [i32; 8],
    /// Factor to the SI unit.
    pub factor: f64,
}

pub(super) const BASE_NAMES: [&str; 8] = ["kg", "m", "s", "A", "K", "mol", "cd", "rad"];

/// A unit symbol: its base exponents and factor.
fn symbol(name: &str) -> Option<BaseUnit> {
    let e = |kg, m, s, rad| BaseUnit {
        exponents: [kg, m, s, 0, 0, 0, 0, rad],
        factor: 1.0,
    };
    let base = BASE_NAMES.iter().position(|b| *b == name);
    if let Some(i) = base {
        let mut exponents = [0; 8];
        exponents[i] = 1;
        return Some(BaseUnit {
            exponents,
            factor: 1.0,
        });
    }
    Some(match name {
        "N" => e(1, 1, -2, 0),
        "J" => e(1, 2, -2, 0),
        "W" => e(1, 2, -3, 0),
        "Hz" => e(0, 0, -1, 0),
        "deg" => BaseUnit {
            factor: std::f64::consts::PI / 180.0,
            ..e(0, 0, 0, 1)
        },
        _ => return None,
    })
}

/// Parse a unit name such as `rad/s2`, `N.m`, `kg.m2`, `m/s^2`, `1/s` or `1`: factors
/// separated by `.`, each a symbol with an optional (possibly `^`-prefixed, signed) integer
/// exponent; everything after a `/` is in the denominator.
pub(super) fn parse_unit(unit: &str) -> Result<BaseUnit, String> {
    let mut result = BaseUnit {
        exponents: [0; 8],
        factor: 1.0,
    };
    for (part_index, part) in unit.split('/').enumerate() {
        let sign = if part_index == 0 { 1 } else { -1 };
        for factor in part.split('.') {
            if factor == "1" {
                continue;
            }
            let split = factor
                .find(|c: char| !c.is_ascii_alphabetic())
                .unwrap_or(factor.len());
            let (name, exponent) = factor.split_at(split);
            let exponent = exponent.strip_prefix('^').unwrap_or(exponent);
            let exponent: i32 = if exponent.is_empty() {
                1
            } else {
                exponent
                    .parse()
                    .map_err(|_| format!("bad exponent in '{factor}'"))?
            };
            let base = symbol(name).ok_or_else(|| format!("unknown symbol '{name}'"))?;
            for (r, b) in result.exponents.iter_mut().zip(base.exponents) {
                *r += sign * exponent * b;
            }
            result.factor *= base.factor.powi(sign * exponent);
        }
    }
    Ok(result)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units_reduce_to_si_base_exponents() {
        // Oracle: the SI definitions (N = kg m s^-2), written out by hand.
        let cases: [(&str, [i32; 8]); 9] = [
            ("rad", [0, 0, 0, 0, 0, 0, 0, 1]),
            ("rad/s", [0, 0, -1, 0, 0, 0, 0, 1]),
            ("rad/s2", [0, 0, -2, 0, 0, 0, 0, 1]),
            ("rad/s^2", [0, 0, -2, 0, 0, 0, 0, 1]),
            ("m/s", [0, 1, -1, 0, 0, 0, 0, 0]),
            ("N.m", [1, 2, -2, 0, 0, 0, 0, 0]),
            ("kg.m2", [1, 2, 0, 0, 0, 0, 0, 0]),
            ("1/s", [0, 0, -1, 0, 0, 0, 0, 0]),
            ("1", [0; 8]),
        ];
        for (unit, exponents) in cases {
            assert_eq!(parse_unit(unit).unwrap().exponents, exponents, "{unit}");
        }
        let deg = parse_unit("deg/s").unwrap();
        assert!((deg.factor - std::f64::consts::PI / 180.0).abs() < 1e-15);
        assert!(parse_unit("furlong").is_err());
        assert!(parse_unit("m^x").is_err());
    }
}
