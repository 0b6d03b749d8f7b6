//! The 10 Hz loop: a [`Session`] keeps the tracks of what a tracker reports frame by frame
//! and a static HD map indexed once, and predicts pairs within a deadline.

mod frame;

pub use frame::{Frame, Object};
