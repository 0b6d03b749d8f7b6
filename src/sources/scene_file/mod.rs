//! Scene files: one agent pair's model input as JSON ([`json`], read and written) or as the
//! reference preprocessing's `.npz` ([`npz`]).
//!
//! Both readers check what the scene model leaves to them: a box size (length, width, height:
//! columns 5, 6 and 7 of an agent's state rows in `ego_state` and `neighbors_state`) that is
//! negative is an [`Error::Invalid`] naming the array, the agent, the step and the field
//! (padding rows are zeros, and non-finite values are the scene model's
//! [`Error::NonFinite`]); object types in the metadata outside WOMD's 0..=4 are an
//! [`Error::Category`].

mod json;
mod npz;

pub use json::SceneJson;

use crate::error::{Error, Result};
use crate::scene::{HISTORY, STATE_DIM, SceneArrays, SceneMeta};

/// The box columns of an agent's state row.
const BOX_COLUMNS: [(usize, &str); 3] = [(5, "length"), (6, "width"), (7, "height")];

/// Refuses negative box sizes in the agents' rows and metadata object types outside 0..=4.
pub(crate) fn check_boxes_and_types(arrays: &SceneArrays, meta: &SceneMeta) -> Result<()> {
    let agents = [
        ("ego_state", &arrays.ego_state),
        ("neighbors_state", &arrays.neighbors_state),
    ];
    for (what, data) in agents {
        for (r, row) in data.chunks_exact(STATE_DIM).enumerate() {
            for (col, field) in BOX_COLUMNS {
                if row[col] < 0.0 {
                    let (agent, step) = (r / HISTORY, r % HISTORY);
                    return Err(Error::Invalid(format!(
                        "{what}: agent {agent} step {step} {field} is {}: a box size cannot be \
                         negative",
                        row[col]
                    )));
                }
            }
        }
    }
    if let Some(types) = meta.object_types {
        for (i, t) in types.into_iter().enumerate() {
            if !(0..=4).contains(&t) {
                return Err(Error::Category {
                    what: format!("object_types[{i}]"),
                    index: vec![i],
                    value: t as f32,
                    limit: 5,
                });
            }
        }
    }
    Ok(())
}
