//! JSON documents: size and nesting depth checked before serde sees the text.

use crate::error::Result;
use crate::limits;
use serde::de::DeserializeOwned;
use std::path::Path;

/// The deepest nesting of arrays and objects in `text` (a linear scan that skips strings).
fn depth(text: &str) -> u64 {
    let (mut depth, mut deepest) = (0u64, 0u64);
    let (mut in_string, mut escaped) = (false, false);
    for b in text.bytes() {
        if in_string {
            match (escaped, b) {
                (true, _) => escaped = false,
                (false, b'\\') => escaped = true,
                (false, b'"') => in_string = false,
                _ => {}
            }
            continue;
        }
        match b {
            b'"' => in_string = true,
            b'[' | b'{' => {
                depth += 1;
                deepest = deepest.max(depth);
            }
            b']' | b'}' => depth = depth.saturating_sub(1),
            _ => {}
        }
    }
    deepest
}

/// Checks `text` against `max_bytes` (the constant `name`) and [`limits::JSON_MAX_DEPTH`],
/// then parses it; `input` names the document in limit errors. Syntax errors are
/// [`Error::Json`].
pub(crate) fn parse<T: DeserializeOwned>(
    text: &str,
    input: impl std::fmt::Display,
    name: &'static str,
    max_bytes: u64,
) -> Result<T> {
    limits::check(name, max_bytes, "the JSON size", &input, text.len() as u64)?;
    limits::check(
        "JSON_MAX_DEPTH",
        limits::JSON_MAX_DEPTH,
        "the JSON nesting depth",
        &input,
        depth(text),
    )?;
    Ok(serde_json::from_str(text)?)
}

/// Reads the JSON file `path` of at most `max_bytes` (the constant `name`) and parses it as
/// [`parse`] does; errors name the file.
pub(crate) fn read<T: DeserializeOwned>(
    path: &Path,
    name: &'static str,
    max_bytes: u64,
) -> Result<T> {
    let text = super::read_text(path, name, max_bytes)?;
    parse(&text, path.display(), name, max_bytes).map_err(|e| super::in_file(path, e))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Error;

    #[test]
    fn depth_skips_strings_and_escapes() {
        // Worked by hand: two levels, the brackets inside the strings do not count.
        assert_eq!(depth(r#"{"a": ["[[[", "\"{{", 1]}"#), 2);
        assert_eq!(depth("1"), 0);
        assert_eq!(depth(&"[".repeat(40)), 40);
    }

    #[test]
    fn deep_json_is_a_named_limit() {
        let text = format!("{}{}", "[".repeat(1000), "]".repeat(1000));
        let e =
            parse::<serde_json::Value>(&text, "test", "SCENE_JSON_MAX_BYTES", 1 << 20).unwrap_err();
        assert!(
            matches!(
                &e,
                Error::Limit {
                    name: "JSON_MAX_DEPTH",
                    value: 1000,
                    ..
                }
            ),
            "{e}"
        );
        let e =
            parse::<serde_json::Value>("[1, 2]", "test", "SCENE_JSON_MAX_BYTES", 3).unwrap_err();
        assert!(
            matches!(
                &e,
                Error::Limit {
                    name: "SCENE_JSON_MAX_BYTES",
                    value: 6,
                    ..
                }
            ),
            "{e}"
        );
    }
}
