//! Arguments from C, checked before they are used: an array is a slice only when its pointer is
//! non-NULL and aligned (NULL is accepted with a length of 0), an output array must not overlap
//! the value-reference array, and an out-parameter must be non-NULL.

use crate::fault::{refused, Fault};

/// The checks `input` and `output` share: NULL only with a length of 0, aligned, a length that
/// fits the address space. `Ok(false)` for an empty array.
fn check_array<T>(data: *const T, len: usize, what: &str) -> Result<bool, Fault> {
    if len == 0 {
        return Ok(false);
    }
    if data.is_null() {
        return refused(format!("{what} is NULL with a length of {len}"));
    }
    if !data.is_aligned() {
        return refused(format!("{what} ({data:p}) is not aligned"));
    }
    if len > isize::MAX as usize / size_of::<T>().max(1) {
        return refused(format!("{what}: length {len} is impossible"));
    }
    Ok(true)
}

/// A C input array as a slice: NULL is accepted only when `len` is 0.
///
/// # Safety
/// When `len > 0` and `data` is not NULL, `data` points to `len` initialized values that stay
/// valid and unmodified for `'a`.
pub unsafe fn input<'a, T>(data: *const T, len: usize, what: &str) -> Result<&'a [T], Fault> {
    if !check_array(data, len, what)? {
        return Ok(&[]);
    }
    // SAFETY: non-NULL, aligned, size checked; validity for `len` values is the caller's part.
    Ok(unsafe { std::slice::from_raw_parts(data, len) })
}

/// A C output array as a slice (NULL only when `len` is 0), refused when it overlaps `other`
/// (the value-reference array), so that the two slices never alias.
///
/// # Safety
/// When `len > 0` and `data` is not NULL, `data` points to `len` writable values valid for `'a`
/// and not otherwise accessed meanwhile.
pub unsafe fn output<'a, T>(
    data: *mut T,
    len: usize,
    what: &str,
    other: &[u32],
) -> Result<&'a mut [T], Fault> {
    if !check_array(data.cast_const(), len, what)? {
        return Ok(&mut []);
    }
    let start = data as usize;
    let end = start + len * size_of::<T>();
    let other_start = other.as_ptr() as usize;
    let other_end = other_start + size_of_val(other);
    if !other.is_empty() && start < other_end && other_start < end {
        return refused(format!("{what} overlaps the value-reference array"));
    }
    // SAFETY: non-NULL, aligned, size checked, disjoint from `other`; validity is the caller's.
    Ok(unsafe { std::slice::from_raw_parts_mut(data, len) })
}

/// A C out-parameter (`T*`) as a reference; NULL refused.
///
/// # Safety
/// A non-NULL `data` points to a writable `T` valid for `'a`.
pub unsafe fn out_param<'a, T>(data: *mut T, what: &str) -> Result<&'a mut T, Fault> {
    if data.is_null() {
        return refused(format!("{what} is NULL"));
    }
    if !data.is_aligned() {
        return refused(format!("{what} ({data:p}) is not aligned"));
    }
    // SAFETY: non-NULL and aligned; validity is the caller's part.
    Ok(unsafe { &mut *data })
}
