//! The legend's font: Hack Regular (MIT / Bitstream Vera licence), embedded by the
//! `epaint_default_fonts` crate, registered with plotters' pure-Rust `ab_glyph` text path, so
//! that drawing text needs no system fonts or fontconfig.

use crate::error::{Error, Result};
use plotters::style::{FontStyle, register_font};
use std::sync::OnceLock;

/// Registers the font once per process under the family the drawing code names.
pub(super) fn register() -> Result<()> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        register_font(
            "monospace",
            FontStyle::Normal,
            epaint_default_fonts::HACK_REGULAR,
        )
        .is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(Error::Render("the embedded font could not be read".into()))
    }
}
