//! The tests that draw (features `render` and `cli`), one binary: PNG, SVG, GIF and HTML
//! pictures, the browser checks of the viewer, and the Lanelet2 maps.
//!
//! Each file is one module: a group of tests as it was one binary, linked once here.

#[path = "../common/mod.rs"]
mod common;
#[path = "../fuzz_support/lanelet2.rs"]
mod fuzz_lanelet2;
#[path = "../render_support/mod.rs"]
mod render_support;

mod lanelet2;
mod render_cli;
mod render_input;
mod render_motion;
mod render_png;
mod render_scenario;
mod render_svg;
mod render_womd;
mod womd_hardening;
