//! Pointers the importer passes, turned into slices and references after their checks: NULL
//! with a non-zero count is fmi3Error, NULL with zero is an empty slice.

use crate::fmi_common::status::{CallResult, Failure, Status};

/// The slice behind an input array; empty for a zero count whatever the pointer.
///
/// # Safety
/// A non-NULL `ptr` must point to `n` valid, aligned elements for the call.
pub unsafe fn input<'a, T>(ptr: *const T, n: usize, what: &str) -> Result<&'a [T], Failure> {
    if n == 0 {
        return Ok(&[]);
    }
    check_array(ptr.is_null(), n, size_of::<T>(), what)?;
    // SAFETY: non-NULL, and the importer guarantees `n` elements (FMI contract).
    Ok(unsafe { std::slice::from_raw_parts(ptr, n) })
}

/// The slice behind an output array; empty for a zero count whatever the pointer.
///
/// # Safety
/// A non-NULL `ptr` must point to `n` writable, aligned elements for the call.
pub unsafe fn output<'a, T>(ptr: *mut T, n: usize, what: &str) -> Result<&'a mut [T], Failure> {
    if n == 0 {
        return Ok(&mut []);
    }
    check_array(ptr.is_null(), n, size_of::<T>(), what)?;
    // SAFETY: non-NULL, and the importer guarantees `n` writable elements (FMI contract).
    Ok(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
}

fn check_array(is_null: bool, n: usize, size: usize, what: &str) -> Result<(), Failure> {
    if is_null {
        return Err(Failure::error(format!(
            "{what} is NULL but its length is {n}"
        )));
    }
    if n > isize::MAX as usize / size.max(1) {
        return Err(Failure::error(format!(
            "{what} length {n} is impossibly large"
        )));
    }
    Ok(())
}

/// A single value the function writes through a pointer.
///
/// # Safety
/// A non-NULL `ptr` must be valid for reads and writes of one `T`.
pub unsafe fn out_value<'a, T>(ptr: *mut T, what: &str) -> Result<&'a mut T, Failure> {
    // SAFETY: forwarded from the caller's contract.
    unsafe { ptr.as_mut() }.ok_or_else(|| Failure::error(format!("{what} is NULL")))
}

/// Replace the value behind the in-out pointer `ptr` (checked first) with `update` of it:
/// `Ok` once written.
///
/// # Safety
/// As [`out_value`], and `*ptr` initialised.
pub unsafe fn update_out<T: Copy>(
    ptr: *mut T,
    what: &str,
    update: impl FnOnce(T) -> Result<T, Failure>,
) -> CallResult {
    // SAFETY: forwarded from the caller's contract.
    let slot = unsafe { out_value(ptr, what) }?;
    *slot = update(*slot)?;
    Ok(Status::Ok)
}
