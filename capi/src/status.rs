//! Status codes, the thread-local last-error message, and the panic boundary every entry point
//! runs its body in.

use std::cell::RefCell;
use std::ffi::{CStr, CString, c_char};
use std::panic::{self, AssertUnwindSafe};

/// What a function returns: `JAM_OK` (0) on success, else the kind of failure. On failure
/// `jam_last_error()` names the problem and no out-parameter has been written.
///
/// Every error of the Rust library has a kind (`jam::ErrorKind`), and the status is the
/// kind's, whatever the function: input → `JAM_ERROR_INVALID_INPUT`, format →
/// `JAM_ERROR_FORMAT`, weights → `JAM_ERROR_WEIGHTS`, limit → `JAM_ERROR_LIMIT`, io →
/// `JAM_ERROR_IO`, inference → `JAM_ERROR_INFERENCE`, internal → `JAM_ERROR_INTERNAL`.
/// `JAM_ERROR_NULL_ARGUMENT` is the C API's own.
#[repr(i32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[allow(non_camel_case_types)]
pub enum JamStatus {
    /// Success; the out-parameters are written.
    JAM_OK = 0,
    /// A required pointer argument is NULL (the message names the argument).
    JAM_ERROR_NULL_ARGUMENT = 1,
    /// An argument is invalid: a non-finite number in the model's input arrays, a value
    /// outside its table, an unknown track id, a too-short history or array, an index out of
    /// range, a misaligned pointer.
    JAM_ERROR_INVALID_INPUT = 2,
    /// The weights parse but do not describe a JAM model (a weight missing or of the wrong
    /// shape, an inconsistent configuration).
    JAM_ERROR_WEIGHTS = 3,
    /// The network failed on valid input (for example it produced a non-finite value, which
    /// is never returned as data).
    JAM_ERROR_INFERENCE = 4,
    /// A bug in jam: a panic caught at the boundary or a broken internal invariant. The
    /// objects passed in are unchanged and may still be used and freed.
    JAM_ERROR_INTERNAL = 5,
    /// A file or buffer could not be parsed (weights, a scene JSON, ...).
    JAM_ERROR_FORMAT = 6,
    /// An input claims or needs more than one of the library's documented limits allows.
    JAM_ERROR_LIMIT = 7,
    /// A file could not be read (the message names it and the system's reason).
    JAM_ERROR_IO = 8,
}

impl JamStatus {
    /// The status of a library error: its kind's, one table for every function.
    pub(crate) fn of_kind(kind: jam_core::ErrorKind) -> JamStatus {
        use jam_core::ErrorKind as K;
        match kind {
            K::Input => JamStatus::JAM_ERROR_INVALID_INPUT,
            K::Format => JamStatus::JAM_ERROR_FORMAT,
            K::Weights => JamStatus::JAM_ERROR_WEIGHTS,
            K::Limit => JamStatus::JAM_ERROR_LIMIT,
            K::Io => JamStatus::JAM_ERROR_IO,
            K::Inference => JamStatus::JAM_ERROR_INFERENCE,
            // `ErrorKind` is non-exhaustive: a kind added later is a bug here until mapped.
            _ => JamStatus::JAM_ERROR_INTERNAL,
        }
    }
}

/// Why a call failed: its status and the message `jam_last_error()` returns.
#[derive(Debug)]
pub(crate) struct Failure {
    pub(crate) status: JamStatus,
    pub(crate) message: String,
}

/// `Result` with [`Failure`].
pub(crate) type Result<T, E = Failure> = std::result::Result<T, E>;

impl Failure {
    fn new(status: JamStatus, message: impl Into<String>) -> Self {
        Failure {
            status,
            message: message.into(),
        }
    }

    /// A NULL pointer where `name` is required.
    pub(crate) fn null(name: &str) -> Self {
        Self::new(
            JamStatus::JAM_ERROR_NULL_ARGUMENT,
            format!("argument `{name}` is NULL"),
        )
    }

    /// An invalid argument.
    pub(crate) fn invalid(message: impl Into<String>) -> Self {
        Self::new(JamStatus::JAM_ERROR_INVALID_INPUT, message)
    }

    /// A broken invariant inside jam.
    pub(crate) fn internal(message: impl Into<String>) -> Self {
        Self::new(
            JamStatus::JAM_ERROR_INTERNAL,
            format!("internal error: {}", message.into()),
        )
    }

    /// A library error, with the status of its kind ([`JamStatus::of_kind`]).
    pub(crate) fn from_error(e: jam_core::Error) -> Self {
        Self::new(JamStatus::of_kind(e.kind()), e.to_string())
    }

    /// An error while loading weights: [`Failure::from_error`].
    pub(crate) fn weights(e: jam_core::Error) -> Self {
        Self::from_error(e)
    }

    /// An error while building scenes or predicting: [`Failure::from_error`].
    pub(crate) fn predict(e: jam_core::Error) -> Self {
        Self::from_error(e)
    }

    /// The same failure with `context` in front of its message.
    pub(crate) fn context(self, context: impl std::fmt::Display) -> Self {
        Self::new(self.status, format!("{context}: {}", self.message))
    }
}

thread_local! {
    /// The message of the last failed call on this thread (empty after a successful one).
    static LAST_ERROR: RefCell<CString> = RefCell::new(CString::default());
}

fn set_last_error(message: &str) {
    // A message with an interior NUL would be cut short in C; show the NULs instead.
    let message = CString::new(message.replace('\0', "\\0")).unwrap_or_default();
    // `try_with`: during thread teardown the slot may be gone; the status still reports.
    let _ = LAST_ERROR.try_with(|slot| {
        if let Ok(mut slot) = slot.try_borrow_mut() {
            *slot = message;
        }
    });
}

fn clear_last_error() {
    let _ = LAST_ERROR.try_with(|slot| {
        if let Ok(mut slot) = slot.try_borrow_mut()
            && !slot.as_bytes().is_empty()
        {
            *slot = CString::default();
        }
    });
}

/// The text of a panic payload.
fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "(a panic without a message)".to_string()
    }
}

/// Runs an entry point's body: clears the last error, catches any panic (which becomes
/// `JAM_ERROR_INTERNAL`), and records the message of a failure. Bodies validate every argument
/// and compute everything before they write an out-parameter or change an object, so a
/// failure or a caught panic leaves the caller's objects as they were.
pub(crate) fn boundary(body: impl FnOnce() -> Result<()>) -> JamStatus {
    clear_last_error();
    match panic::catch_unwind(AssertUnwindSafe(body)) {
        Ok(Ok(())) => JamStatus::JAM_OK,
        Ok(Err(failure)) => {
            set_last_error(&failure.message);
            failure.status
        }
        Err(payload) => {
            let message = panic_message(payload.as_ref());
            // Dropping a payload may itself panic; that must not unwind into C either.
            let _ = panic::catch_unwind(AssertUnwindSafe(move || drop(payload)));
            set_last_error(&format!(
                "internal error: jam panicked ({message}); please report this bug"
            ));
            JamStatus::JAM_ERROR_INTERNAL
        }
    }
}

/// The message of the last failed call on the calling thread, or "" when the last call
/// succeeded. Every call of a function returning `JamStatus` replaces it. The string is
/// NUL-terminated UTF-8, owned by the library, and valid until the next call of a jam
/// function on the same thread: copy it to keep it. Never NULL.
#[unsafe(no_mangle)]
pub extern "C" fn jam_last_error() -> *const c_char {
    const EMPTY: &CStr = c"";
    // A thread being torn down has no slot; "" is the honest answer then.
    LAST_ERROR
        .try_with(|slot| match slot.try_borrow() {
            // The CString's buffer stays put until the next call replaces the slot.
            Ok(message) => message.as_ptr(),
            Err(_) => EMPTY.as_ptr(),
        })
        .unwrap_or(EMPTY.as_ptr())
}

/// The name of a status code ("JAM_OK", "JAM_ERROR_WEIGHTS", ...), or "JAM_ERROR_UNKNOWN" for
/// a value that is not one. A static string; never NULL.
#[unsafe(no_mangle)]
pub extern "C" fn jam_status_name(status: i32) -> *const c_char {
    let name: &CStr = match status {
        0 => c"JAM_OK",
        1 => c"JAM_ERROR_NULL_ARGUMENT",
        2 => c"JAM_ERROR_INVALID_INPUT",
        3 => c"JAM_ERROR_WEIGHTS",
        4 => c"JAM_ERROR_INFERENCE",
        5 => c"JAM_ERROR_INTERNAL",
        6 => c"JAM_ERROR_FORMAT",
        7 => c"JAM_ERROR_LIMIT",
        8 => c"JAM_ERROR_IO",
        _ => c"JAM_ERROR_UNKNOWN",
    };
    name.as_ptr()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn last_error() -> String {
        // SAFETY: `jam_last_error` returns a NUL-terminated string that stays valid until the
        // next jam call on this thread; it is copied before any other call.
        unsafe { CStr::from_ptr(jam_last_error()) }
            .to_string_lossy()
            .into_owned()
    }

    /// A panic inside an entry point becomes `JAM_ERROR_INTERNAL` with its message, the
    /// out-parameter stays unwritten, and the next call starts clean.
    #[test]
    fn panic_is_caught_at_the_boundary() {
        /// An entry point written as every exported one is, whose body panics after the
        /// argument checks and before it writes its out-parameter.
        extern "C" fn panicking_entry_point(out: *mut i32) -> JamStatus {
            boundary(|| {
                if out.is_null() {
                    return Err(Failure::null("out"));
                }
                let v: Vec<i32> = Vec::new();
                let value = v[3]; // index out of bounds: panics
                // SAFETY: `out` is non-NULL and points to the caller's i32.
                unsafe { out.write(value) };
                Ok(())
            })
        }
        let mut out = 7;
        let status = panicking_entry_point(&mut out);
        assert_eq!(status, JamStatus::JAM_ERROR_INTERNAL);
        assert_eq!(out, 7, "out-parameter written despite the failure");
        let message = last_error();
        assert!(message.contains("jam panicked"), "{message}");
        assert!(message.contains("index out of bounds"), "{message}");
        assert_eq!(
            boundary(|| Ok(())),
            JamStatus::JAM_OK,
            "a success after the panic"
        );
        assert_eq!(last_error(), "");
    }

    #[test]
    fn failures_set_the_message_and_successes_clear_it() {
        let status = boundary(|| Err(Failure::null("predictor")));
        assert_eq!(status, JamStatus::JAM_ERROR_NULL_ARGUMENT);
        assert_eq!(last_error(), "argument `predictor` is NULL");
        let status = boundary(|| Err(Failure::invalid("a\0b")));
        assert_eq!(status, JamStatus::JAM_ERROR_INVALID_INPUT);
        assert_eq!(last_error(), "a\\0b");
        boundary(|| Ok(()));
        assert_eq!(last_error(), "");
    }

    /// The last error is per thread.
    #[test]
    fn last_error_is_thread_local() {
        boundary(|| Err(Failure::invalid("here")));
        std::thread::spawn(|| {
            assert_eq!(last_error(), "");
            boundary(|| Err(Failure::invalid("there")));
            assert_eq!(last_error(), "there");
        })
        .join()
        .unwrap();
        assert_eq!(last_error(), "here");
    }

    /// The names are the enum's (checked against the variants' own values).
    #[test]
    fn status_names() {
        for (status, name) in [
            (JamStatus::JAM_OK, "JAM_OK"),
            (
                JamStatus::JAM_ERROR_NULL_ARGUMENT,
                "JAM_ERROR_NULL_ARGUMENT",
            ),
            (
                JamStatus::JAM_ERROR_INVALID_INPUT,
                "JAM_ERROR_INVALID_INPUT",
            ),
            (JamStatus::JAM_ERROR_WEIGHTS, "JAM_ERROR_WEIGHTS"),
            (JamStatus::JAM_ERROR_INFERENCE, "JAM_ERROR_INFERENCE"),
            (JamStatus::JAM_ERROR_INTERNAL, "JAM_ERROR_INTERNAL"),
            (JamStatus::JAM_ERROR_FORMAT, "JAM_ERROR_FORMAT"),
            (JamStatus::JAM_ERROR_LIMIT, "JAM_ERROR_LIMIT"),
            (JamStatus::JAM_ERROR_IO, "JAM_ERROR_IO"),
        ] {
            // SAFETY: `jam_status_name` returns a static NUL-terminated string.
            let got = unsafe { CStr::from_ptr(jam_status_name(status as i32)) };
            assert_eq!(got.to_str().unwrap(), name);
        }
        // SAFETY: as above.
        let got = unsafe { CStr::from_ptr(jam_status_name(99)) };
        assert_eq!(got.to_str().unwrap(), "JAM_ERROR_UNKNOWN");
    }
}
