//! Turning C arguments into Rust values: NULL, alignment and length checks, out-parameters,
//! strings and handles.

use crate::status::{Failure, Result};
use std::ffi::{CStr, c_char};
use std::path::PathBuf;

fn check_aligned<T>(ptr: *const T, name: &str) -> Result<()> {
    if ptr.is_aligned() {
        Ok(())
    } else {
        Err(Failure::invalid(format!(
            "argument `{name}` is not aligned for its type ({ptr:p}, alignment {})",
            std::mem::align_of::<T>()
        )))
    }
}

/// A shared reference from a C pointer; NULL is `JAM_ERROR_NULL_ARGUMENT` naming `name`.
///
/// # Safety
/// `ptr` is NULL or points to a live `T` that nothing mutates during `'a`.
pub(crate) unsafe fn arg<'a, T>(ptr: *const T, name: &str) -> Result<&'a T> {
    if ptr.is_null() {
        return Err(Failure::null(name));
    }
    check_aligned(ptr, name)?;
    // SAFETY: non-NULL and aligned (checked); live and unaliased by mutation (the caller's
    // contract).
    Ok(unsafe { &*ptr })
}

/// An optional shared reference from a C pointer: NULL is `None`.
///
/// # Safety
/// As [`arg`].
pub(crate) unsafe fn opt_arg<'a, T>(ptr: *const T, name: &str) -> Result<Option<&'a T>> {
    if ptr.is_null() {
        return Ok(None);
    }
    // SAFETY: the caller's contract, passed on.
    unsafe { arg(ptr, name) }.map(Some)
}

/// An exclusive reference from a C pointer; NULL is `JAM_ERROR_NULL_ARGUMENT` naming `name`.
///
/// # Safety
/// `ptr` is NULL or points to a live `T` that nothing else reads or writes during `'a`.
pub(crate) unsafe fn arg_mut<'a, T>(ptr: *mut T, name: &str) -> Result<&'a mut T> {
    if ptr.is_null() {
        return Err(Failure::null(name));
    }
    check_aligned(ptr.cast_const(), name)?;
    // SAFETY: non-NULL and aligned (checked); live and not accessed elsewhere (the caller's
    // contract).
    Ok(unsafe { &mut *ptr })
}

/// A slice from a C pointer and an element count. An empty array may be NULL; a non-empty one
/// must not be.
///
/// # Safety
/// `ptr` is NULL or points to `len` live, initialised `T`s that nothing mutates during `'a`.
pub(crate) unsafe fn slice<'a, T>(ptr: *const T, len: usize, name: &str) -> Result<&'a [T]> {
    if len == 0 {
        return Ok(&[]);
    }
    if ptr.is_null() {
        return Err(Failure::null(name));
    }
    check_aligned(ptr, name)?;
    if len.saturating_mul(std::mem::size_of::<T>()) > isize::MAX as usize {
        return Err(Failure::invalid(format!(
            "argument `{name}`: {len} elements do not fit in memory"
        )));
    }
    // SAFETY: non-NULL, aligned, `len` elements within isize::MAX bytes (checked); live,
    // initialised and not mutated (the caller's contract).
    Ok(unsafe { std::slice::from_raw_parts(ptr, len) })
}

/// A NUL-terminated string argument as a path (bytes as they are on Unix, UTF-8 elsewhere).
///
/// # Safety
/// `ptr` is NULL or points to a NUL-terminated string that stays unchanged during the call.
pub(crate) unsafe fn path(ptr: *const c_char, name: &str) -> Result<PathBuf> {
    if ptr.is_null() {
        return Err(Failure::null(name));
    }
    // SAFETY: non-NULL; NUL-terminated and unchanged (the caller's contract).
    let bytes = unsafe { CStr::from_ptr(ptr) }.to_bytes();
    #[cfg(unix)]
    {
        use std::os::unix::ffi::OsStrExt;
        Ok(PathBuf::from(std::ffi::OsStr::from_bytes(bytes)))
    }
    #[cfg(not(unix))]
    {
        std::str::from_utf8(bytes)
            .map(PathBuf::from)
            .map_err(|_| Failure::invalid(format!("argument `{name}` is not UTF-8")))
    }
}

/// A NUL-terminated UTF-8 string argument.
///
/// # Safety
/// As [`path`].
pub(crate) unsafe fn string(ptr: *const c_char, name: &str) -> Result<String> {
    if ptr.is_null() {
        return Err(Failure::null(name));
    }
    // SAFETY: non-NULL; NUL-terminated and unchanged (the caller's contract).
    let bytes = unsafe { CStr::from_ptr(ptr) }.to_bytes();
    String::from_utf8(bytes.to_vec())
        .map_err(|_| Failure::invalid(format!("argument `{name}` is not UTF-8")))
}

/// An out-parameter, checked (non-NULL, aligned) before any work is done and written only at
/// the end, on success.
pub(crate) struct Out<T> {
    ptr: *mut T,
}

impl<T> Out<T> {
    /// Checks `ptr`; NULL is `JAM_ERROR_NULL_ARGUMENT` naming `name`.
    pub(crate) fn new(ptr: *mut T, name: &str) -> Result<Self> {
        if ptr.is_null() {
            return Err(Failure::null(name));
        }
        check_aligned(ptr.cast_const(), name)?;
        Ok(Out { ptr })
    }

    /// Writes the value (without reading or dropping what was there).
    ///
    /// # Safety
    /// The pointer given to [`Out::new`] points to writable memory for a `T`.
    pub(crate) unsafe fn write(self, value: T) {
        // SAFETY: non-NULL and aligned (checked in `new`); writable (the caller's contract).
        unsafe { self.ptr.write(value) }
    }
}

/// An out-array of `len` elements, checked before any work is done and written only at the end.
pub(crate) struct OutArray<T> {
    ptr: *mut T,
    len: usize,
}

impl<T> OutArray<T> {
    /// Checks `ptr` for `len` elements; NULL is `JAM_ERROR_NULL_ARGUMENT` naming `name`.
    pub(crate) fn new(ptr: *mut T, len: usize, name: &str) -> Result<Self> {
        if ptr.is_null() {
            return Err(Failure::null(name));
        }
        check_aligned(ptr.cast_const(), name)?;
        Ok(OutArray { ptr, len })
    }

    /// Writes `values`, which must hold exactly `len` elements.
    ///
    /// # Safety
    /// The pointer given to [`OutArray::new`] points to writable memory for `len` `T`s.
    pub(crate) unsafe fn write(self, values: Vec<T>) -> Result<()> {
        if values.len() != self.len {
            return Err(Failure::internal(format!(
                "{} results for {} output slots",
                values.len(),
                self.len
            )));
        }
        for (i, value) in values.into_iter().enumerate() {
            // SAFETY: `i < len`; the array is writable for `len` elements (the caller's
            // contract) and aligned (checked in `new`).
            unsafe { self.ptr.add(i).write(value) };
        }
        Ok(())
    }
}

/// Moves `value` to the heap and hands its ownership to C.
pub(crate) fn into_handle<T>(value: T) -> *mut T {
    Box::into_raw(Box::new(value))
}

/// Frees a handle made by [`into_handle`] and sets the caller's pointer to NULL. NULL, or a
/// pointer to NULL, is a no-op.
///
/// # Safety
/// `handle` is NULL or points to a pointer that is NULL or came from [`into_handle`] for a
/// `T`, not freed before, and not used by anyone during or after this call.
pub(crate) unsafe fn free_handle<T>(handle: *mut *mut T, name: &str) -> Result<()> {
    if handle.is_null() {
        return Ok(());
    }
    check_aligned(handle.cast_const(), name)?;
    // SAFETY: non-NULL and aligned (checked); points to the caller's handle variable.
    let inner = unsafe { handle.read() };
    if inner.is_null() {
        return Ok(());
    }
    check_aligned(inner.cast_const(), name)?;
    // SAFETY: `inner` came from `Box::into_raw` for a `T` and is freed once (the contract).
    drop(unsafe { Box::from_raw(inner) });
    // SAFETY: as for the read above.
    unsafe { handle.write(std::ptr::null_mut()) };
    Ok(())
}
