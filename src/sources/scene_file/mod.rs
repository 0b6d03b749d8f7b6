//! Scene files: one agent pair's model input as JSON ([`json`], read and written) or as the
//! reference preprocessing's `.npz` ([`npz`]).

mod json;
mod npz;

pub use json::SceneJson;
