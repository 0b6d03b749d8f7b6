//! HD maps and tracks from other sources than WOMD: Lanelet2 maps ([`lanelet2`]) and
//! INTERACTION-dataset track files ([`interaction`]).

pub mod interaction;
pub mod lanelet2;
pub mod sumo;
