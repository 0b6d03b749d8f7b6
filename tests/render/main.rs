//! The tests that draw (features `render` and `cli`), one binary: PNG, SVG, GIF and HTML
//! pictures and the browser checks of the viewer.
//!
//! Each file is one module: a group of tests as it was one binary, linked once here.

#[path = "../common/mod.rs"]
mod common;
#[path = "../render_support/mod.rs"]
mod render_support;

mod render_cli;
mod render_input;
mod render_motion;
mod render_png;
mod render_scenario;
mod render_svg;
mod render_womd;
mod womd_hardening;
