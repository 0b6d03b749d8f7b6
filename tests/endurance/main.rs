//! The memory endurance tests, in a binary of their own: each measures the resident memory of
//! the whole process, so nothing else may run beside them, and they run one at a time
//! ([`alone`]). They are among the slow checks: ignored by the default `cargo test`, run by
//! `.ci/run` every time (the 10^4-prediction run stays a manual one).

mod predictions;
mod session;

/// Held by each test for its whole run, so that no other test of this binary allocates while
/// it measures.
fn alone() -> std::sync::MutexGuard<'static, ()> {
    static ALONE: std::sync::Mutex<()> = std::sync::Mutex::new(());
    ALONE
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
}
