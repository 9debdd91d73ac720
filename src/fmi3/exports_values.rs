//! The exported FMI 3.0 value accessors: the typed getters and setters, strings, clocks and
//! clock intervals. `nValues` counts every element of the listed variables; the model checks
//! it against its table. Value types this FMU has none of answer fmi3Error unless no value
//! reference is given. Safety contract: see [`super::exports`].

use super::c_types::{
    fmi3Binary, fmi3Boolean, fmi3Clock, fmi3Float32, fmi3Float64, fmi3Int16, fmi3Int32, fmi3Int64,
    fmi3Int8, fmi3IntervalQualifier, fmi3String, fmi3UInt16, fmi3UInt32, fmi3UInt64, fmi3UInt8,
    fmi3ValueReference,
};

use super::logging::c_string_arg;
use super::slices::{input, output};
use crate::fmi_common::status::{CallResult, Failure, Status};

/// The typed accessors the model has: each reads its value references and `n_values` values
/// (`$slice`: `input` or `output`) and calls `$method` of the model, setters (`$modes`: `[mode]`)
/// with the mode of the call state as last argument.
macro_rules! typed_accessors {
    ($states:ident, $slice:ident, $modes:tt; $(
        $(#[$doc:meta])*
        fn $name:ident(values: $value:ty) => $method:ident;
    )+) => {$(
        typed_accessors!(@one $states, $slice, $modes, $(#[$doc])* $name, $value, $method);
    )+};
    (@one $states:ident, $slice:ident, [$($mode:ident)?], $(#[$doc:meta])* $name:ident,
        $value:ty, $method:ident) => {
        guarded_exports! {
            $(#[$doc])*
            pub unsafe extern "C" fn $name(
                vr: *const fmi3ValueReference,
                n_vr: usize,
                values: $value,
                n_values: usize,
            ) in $states => |inst| {
                let vrs = input(vr, n_vr, "valueReferences[]")?;
                let values = $slice(values, n_values, "values[]")?;
                $(let $mode = inst.mode();)?
                inst.model().$method(vrs, values $(, $mode)?)?;
                Ok(Status::Ok)
            };
        }
    };
}

typed_accessors! {
    GET_VALUES, output, [];
    /// Read Float64 variables.
    fn fmi3GetFloat64(values: *mut fmi3Float64) => get_float64;
    /// Read Int32 variables.
    fn fmi3GetInt32(values: *mut fmi3Int32) => get_int32;
    /// Read Int64 variables (enumerations).
    fn fmi3GetInt64(values: *mut fmi3Int64) => get_int64;
    /// Read UInt64 variables (the structural parameter `humans`).
    fn fmi3GetUInt64(values: *mut fmi3UInt64) => get_uint64;
    /// Read Boolean variables.
    fn fmi3GetBoolean(values: *mut fmi3Boolean) => get_boolean;
}

typed_accessors! {
    SET_VALUES, input, [mode];
    /// Write Float64 variables (the model decides what is settable when).
    fn fmi3SetFloat64(values: *const fmi3Float64) => set_float64;
    /// Write Int32 variables.
    fn fmi3SetInt32(values: *const fmi3Int32) => set_int32;
    /// Write Int64 variables (enumerations).
    fn fmi3SetInt64(values: *const fmi3Int64) => set_int64;
    /// Write UInt64 variables (the structural parameter `humans`, in Configuration Mode).
    fn fmi3SetUInt64(values: *const fmi3UInt64) => set_uint64;
    /// Write Boolean variables.
    fn fmi3SetBoolean(values: *const fmi3Boolean) => set_boolean;
}

/// The answer of an accessor of a type this FMU has no variables of.
fn no_variables_of(type_name: &str, n_vr: usize) -> CallResult {
    if n_vr == 0 {
        Ok(Status::Ok)
    } else {
        Err(Failure::error(format!(
            "this FMU has no {type_name} variables"
        )))
    }
}

/// The accessors of value types this FMU has no variables of.
macro_rules! absent_types {
    ($states:ident; $(
        $(#[$doc:meta])*
        fn $name:ident($($arg:ident: $ty:ty),*) => $type_name:literal;
    )+) => {
        guarded_exports! {$(
            $(#[$doc])*
            pub unsafe extern "C" fn $name(
                _vr: *const fmi3ValueReference,
                n_vr: usize,
                $($arg: $ty),*
            ) in $states => |_| no_variables_of($type_name, n_vr);
        )+}
    };
}

absent_types! {
    GET_VALUES;
    /// No Float32 variables: fmi3Error unless empty.
    fn fmi3GetFloat32(_values: *mut fmi3Float32, _n: usize) => "Float32";
    /// No Int8 variables: fmi3Error unless empty.
    fn fmi3GetInt8(_values: *mut fmi3Int8, _n: usize) => "Int8";
    /// No UInt8 variables: fmi3Error unless empty.
    fn fmi3GetUInt8(_values: *mut fmi3UInt8, _n: usize) => "UInt8";
    /// No Int16 variables: fmi3Error unless empty.
    fn fmi3GetInt16(_values: *mut fmi3Int16, _n: usize) => "Int16";
    /// No UInt16 variables: fmi3Error unless empty.
    fn fmi3GetUInt16(_values: *mut fmi3UInt16, _n: usize) => "UInt16";
    /// No UInt32 variables: fmi3Error unless empty.
    fn fmi3GetUInt32(_values: *mut fmi3UInt32, _n: usize) => "UInt32";
    /// No Binary variables: fmi3Error unless empty.
    fn fmi3GetBinary(_sizes: *mut usize, _values: *mut fmi3Binary, _n: usize) => "Binary";
}

absent_types! {
    SET_VALUES;
    /// No Float32 variables: fmi3Error unless empty.
    fn fmi3SetFloat32(_values: *const fmi3Float32, _n: usize) => "Float32";
    /// No Int8 variables: fmi3Error unless empty.
    fn fmi3SetInt8(_values: *const fmi3Int8, _n: usize) => "Int8";
    /// No UInt8 variables: fmi3Error unless empty.
    fn fmi3SetUInt8(_values: *const fmi3UInt8, _n: usize) => "UInt8";
    /// No Int16 variables: fmi3Error unless empty.
    fn fmi3SetInt16(_values: *const fmi3Int16, _n: usize) => "Int16";
    /// No UInt16 variables: fmi3Error unless empty.
    fn fmi3SetUInt16(_values: *const fmi3UInt16, _n: usize) => "UInt16";
    /// No UInt32 variables: fmi3Error unless empty.
    fn fmi3SetUInt32(_values: *const fmi3UInt32, _n: usize) => "UInt32";
    /// No Binary variables: fmi3Error unless empty.
    fn fmi3SetBinary(_sizes: *const usize, _values: *const fmi3Binary, _n: usize) => "Binary";
}

guarded_exports! {
    /// Read String variables; the strings stay valid until the next `fmi3GetString`.
    pub unsafe extern "C" fn fmi3GetString(
        vr: *const fmi3ValueReference,
        n_vr: usize,
        values: *mut fmi3String,
        n_values: usize,
    ) in GET_VALUES => |inst| {
        let vrs = input(vr, n_vr, "valueReferences[]")?;
        inst.get_string(vrs, output(values, n_values, "values[]")?)
    };
    /// Write String variables (UTF-8; the text is copied).
    pub unsafe extern "C" fn fmi3SetString(
        vr: *const fmi3ValueReference,
        n_vr: usize,
        values: *const fmi3String,
        n_values: usize,
    ) in SET_VALUES => |inst| {
        let vrs = input(vr, n_vr, "valueReferences[]")?;
        let pointers = input(values, n_values, "values[]")?;
        let mut texts = Vec::with_capacity(pointers.len());
        for (i, &p) in pointers.iter().enumerate() {
            let text =
                c_string_arg(p).ok_or_else(|| Failure::error(format!("values[{i}] is NULL")))?;
            let text = text
                .to_str()
                .map_err(|_| Failure::error(format!("values[{i}] is not UTF-8")))?;
            texts.push(text);
        }
        let mode = inst.mode();
        inst.model().set_string(vrs, &texts, mode)?;
        Ok(Status::Ok)
    };
    /// Read clocks (one value per clock), in Event Mode.
    pub unsafe extern "C" fn fmi3GetClock(
        vr: *const fmi3ValueReference,
        n_vr: usize,
        values: *mut fmi3Clock,
    ) in EVENT => |inst| {
        let vrs = input(vr, n_vr, "valueReferences[]")?;
        inst.model().get_clock(vrs, output(values, n_vr, "values[]")?)?;
        Ok(Status::Ok)
    };
    /// Tick input clocks (one value per clock), in Event Mode.
    pub unsafe extern "C" fn fmi3SetClock(
        vr: *const fmi3ValueReference,
        n_vr: usize,
        values: *const fmi3Clock,
    ) in EVENT => |inst| {
        let vrs = input(vr, n_vr, "valueReferences[]")?;
        let mode = inst.mode();
        inst.model().set_clock(vrs, input(values, n_vr, "values[]")?, mode)?;
        Ok(Status::Ok)
    };
    /// Clock intervals (s) and their qualifiers, one per clock.
    pub unsafe extern "C" fn fmi3GetIntervalDecimal(
        vr: *const fmi3ValueReference,
        n_vr: usize,
        intervals: *mut fmi3Float64,
        qualifiers: *mut fmi3IntervalQualifier,
    ) in CLOCK_PROPERTIES => |inst| {
        let vrs = input(vr, n_vr, "valueReferences[]")?;
        let intervals = output(intervals, n_vr, "intervals[]")?;
        let qualifiers = output(qualifiers, n_vr, "qualifiers[]")?;
        let mut codes = vec![0_i32; n_vr];
        inst.model().get_interval_decimal(vrs, intervals, &mut codes)?;
        for (slot, code) in qualifiers.iter_mut().zip(codes) {
            *slot = fmi3IntervalQualifier::try_from(code).map_err(|_| {
                Failure::error(format!("the model answered interval qualifier {code}"))
            })?;
        }
        Ok(Status::Ok)
    };
    /// Clock shifts (s): 0 for every clock (the model checks that they are clocks).
    pub unsafe extern "C" fn fmi3GetShiftDecimal(
        vr: *const fmi3ValueReference,
        n_vr: usize,
        shifts: *mut fmi3Float64,
    ) in CLOCK_PROPERTIES => |inst| {
        let vrs = input(vr, n_vr, "valueReferences[]")?;
        let shifts = output(shifts, n_vr, "shifts[]")?;
        let mut codes = vec![0_i32; n_vr];
        inst.model().get_interval_decimal(vrs, shifts, &mut codes)?;
        shifts.fill(0.0);
        Ok(Status::Ok)
    };
}
