//! The controller settings the SafetyController's parameter values describe.

use super::config_error;
use super::method_table::MethodParameter;
use super::table::{ControllerVrs, RealParameter};
use crate::models::enumerations::{Coded, EnumerationType, IndexForm};
use crate::models::state::Values;
use crate::models::ModelError;
use crate::safety::methods::{CbfGains, MethodSettings, PotentialField, SsmParameters};
use crate::safety::{Criterion, SafetyIndex, SafetySettings, VelocitySource};

/// The controller settings that the parameter values describe.
pub(super) fn settings_from(
    values: &Values,
    vr: &ControllerVrs,
    n_human: usize,
) -> Result<SafetySettings, ModelError> {
    let real = |v: u32| values.reals[v as usize];
    let int = |v: u32| values.integers[v as usize];
    // 0: from the robot's braking ability.
    let horizon = Some(real(vr.real(RealParameter::Horizon))).filter(|&h| h != 0.0);
    let [criterion, velocity_source, index_form] = vr.modes.map(int);
    let criterion: Criterion = decode("criterion", criterion)?;
    let source: VelocitySource = decode("velocity_source", velocity_source)?;
    let index = match decode("index_form", index_form)? {
        IndexForm::Quadratic => SafetyIndex::Quadratic {
            k_d: real(vr.real(RealParameter::KD)),
        },
        IndexForm::Normalized => SafetyIndex::General {
            c: real(vr.real(RealParameter::C)),
            k1: real(vr.real(RealParameter::K1)),
        },
    };
    let radius = (0..n_human).map(|i| real(vr.human[i].radius)).collect();
    let dmin = (0..n_human).map(|i| real(vr.human[i].dmin)).collect();
    let mut settings = SafetySettings::new(radius, dmin, real(vr.real(RealParameter::Dt)))
        .dmin(real(vr.real(RealParameter::Dmin)))
        .gamma(real(vr.real(RealParameter::Gamma)))
        .eta(real(vr.real(RealParameter::Eta)))
        .index(index)
        .criterion(criterion)
        .velocity_source(source)
        .horizon(horizon)
        .no_approach(values.booleans[vr.no_approach as usize]);
    settings.epsilon = real(vr.real(RealParameter::Epsilon));
    settings.method = method_from(values, vr)?;
    settings.validate().map_err(config_error)?;
    Ok(settings)
}

/// The method and its parameters that the parameter values describe.
fn method_from(values: &Values, vr: &ControllerVrs) -> Result<MethodSettings, ModelError> {
    use MethodParameter as P;
    let real = |p: MethodParameter| values.reals[vr.method_real(p) as usize];
    Ok(MethodSettings {
        method: decode("method", values.integers[vr.method as usize])?,
        cbf: CbfGains {
            a1: real(P::CbfA1),
            a2: real(P::CbfA2),
        },
        ssm: SsmParameters {
            v_h: real(P::VH),
            t_r: real(P::TR),
            // 0: from the robot's braking ability.
            t_s: Some(real(P::TS)).filter(|&t| t != 0.0),
            c: real(P::C),
            z_d: real(P::ZD),
            z_r: real(P::ZR),
        },
        pfm: PotentialField {
            k_rep: real(P::KRep),
            d0: real(P::D0),
        },
    })
}

/// The variant of an enumeration parameter's value; the error lists the items.
fn decode<T: Coded>(name: &str, value: i32) -> Result<T, ModelError> {
    T::from_code(value).ok_or_else(|| {
        let ty: &EnumerationType = T::TYPE;
        ModelError::InvalidValue {
            name: name.into(),
            value: value.to_string(),
            why: format!("must be one of {}: {}", ty.name, ty.listing()),
        }
    })
}
