//! The file formats the crate reads from untrusted input, each with its limits
//! ([`crate::limits`]) checked before anything of a claimed size is allocated: zip archives
//! (npz, `.pth`), `.npy` arrays and JSON documents. The weight formats built on them live in
//! [`crate::model::weights`].
//!
//! Nothing here panics on any input, and nothing recurses over input data.

pub(crate) mod json;
pub(crate) mod npy;
pub(crate) mod zip;

use crate::error::{Error, Result};
use crate::limits;
use std::io::Read;
use std::path::Path;

/// Reads a whole file of at most `limit` bytes (the constant `name` in [`crate::limits`]),
/// without trusting its reported length (a pipe or `/dev/zero` reports none).
pub(crate) fn read_file(path: &Path, name: &'static str, limit: u64) -> Result<Vec<u8>> {
    let file = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
    let reported = file.metadata().map(|m| m.len()).unwrap_or(0);
    limits::check(name, limit, "the file size", path.display(), reported)?;
    let mut bytes = Vec::with_capacity(usize::try_from(reported).unwrap_or(0));
    file.take(limit.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(|e| Error::io(path, e))?;
    limits::check(
        name,
        limit,
        "the file size",
        path.display(),
        bytes.len() as u64,
    )?;
    Ok(bytes)
}

/// Reads a whole UTF-8 text file of at most `limit` bytes (see [`read_file`]).
pub(crate) fn read_text(path: &Path, name: &'static str, limit: u64) -> Result<String> {
    let bytes = read_file(path, name, limit)?;
    String::from_utf8(bytes).map_err(|e| Error::format(path, format!("not UTF-8 text: {e}")))
}

/// `e` as an error about the file `path`, of the same kind and variant: an input error
/// (invalid values in a well-formed file) keeps its fields, its `what` (or message) prefixed
/// with the file; a JSON error, which does not name its file, becomes an [`Error::Format`] of
/// it; every other error (limit, I/O and format errors, which already say which input they
/// concern, and weight, inference and internal errors) is returned as it is.
pub(crate) fn in_file(path: &Path, e: Error) -> Error {
    let named = |what: String| format!("{}: {what}", path.display());
    match e {
        Error::Json(_) => Error::format(path, e),
        Error::Shape {
            what,
            expected,
            found,
        } => Error::Shape {
            what: named(what),
            expected,
            found,
        },
        Error::NonFinite { what, index, value } => Error::NonFinite {
            what: named(what),
            index,
            value,
        },
        Error::Category {
            what,
            index,
            value,
            limit,
        } => Error::Category {
            what: named(what),
            index,
            value,
            limit,
        },
        Error::Invalid(message) => Error::Invalid(named(message)),
        other => other,
    }
}

/// A little-endian byte cursor over untrusted bytes: every read is bounds-checked and fails
/// with a message naming what was being read.
pub(crate) struct Cursor<'a> {
    bytes: &'a [u8],
    pos: usize,
}

impl<'a> Cursor<'a> {
    pub(crate) fn new(bytes: &'a [u8]) -> Self {
        Cursor { bytes, pos: 0 }
    }

    /// Bytes read so far.
    pub(crate) fn pos(&self) -> usize {
        self.pos
    }

    /// Bytes left.
    pub(crate) fn remaining(&self) -> usize {
        self.bytes.len() - self.pos
    }

    /// The next `n` bytes (`n` may be any claimed length: it is checked against what is left).
    pub(crate) fn take(&mut self, n: u64, what: &str) -> std::result::Result<&'a [u8], String> {
        let left = self.remaining();
        match usize::try_from(n) {
            Ok(n) if n <= left => {
                let out = &self.bytes[self.pos..self.pos + n];
                self.pos += n;
                Ok(out)
            }
            _ => Err(format!(
                "{what}: {n} bytes claimed at offset {}, only {left} left",
                self.pos
            )),
        }
    }

    pub(crate) fn array<const N: usize>(
        &mut self,
        what: &str,
    ) -> std::result::Result<[u8; N], String> {
        let bytes = self.take(N as u64, what)?;
        let mut out = [0; N];
        out.copy_from_slice(bytes);
        Ok(out)
    }

    pub(crate) fn u8(&mut self, what: &str) -> std::result::Result<u8, String> {
        Ok(self.array::<1>(what)?[0])
    }

    pub(crate) fn u16(&mut self, what: &str) -> std::result::Result<u16, String> {
        Ok(u16::from_le_bytes(self.array(what)?))
    }

    pub(crate) fn u32(&mut self, what: &str) -> std::result::Result<u32, String> {
        Ok(u32::from_le_bytes(self.array(what)?))
    }

    pub(crate) fn u64(&mut self, what: &str) -> std::result::Result<u64, String> {
        Ok(u64::from_le_bytes(self.array(what)?))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::ErrorKind;

    /// Naming the file keeps every error's kind and variant; only JSON errors, which do not
    /// name their file, become format errors.
    #[test]
    fn naming_the_file_keeps_the_kind() {
        let path = Path::new("scene.json");
        let e = in_file(
            path,
            Error::Category {
                what: "agent 3 type".into(),
                index: vec![3],
                value: 7.0,
                limit: 4,
            },
        );
        let Error::Category {
            what,
            index,
            value,
            limit,
        } = &e
        else {
            panic!("not a category error: {e:?}");
        };
        assert_eq!(
            (what.as_str(), index.as_slice(), *value, *limit),
            ("scene.json: agent 3 type", &[3][..], 7.0, 4)
        );
        let e = in_file(path, Error::Invalid("no target agent".into()));
        assert_eq!(e.kind(), ErrorKind::Input);
        assert_eq!(e.to_string(), "invalid input: scene.json: no target agent");
        for (e, kind) in [
            (Error::Internal("bug".into()), ErrorKind::Internal),
            (Error::Config("6 encoder layers".into()), ErrorKind::Weights),
            (
                Error::NonFiniteOutput("scores".into()),
                ErrorKind::Inference,
            ),
        ] {
            assert_eq!(in_file(path, e).kind(), kind);
        }
        let json = serde_json::from_str::<u32>("x").unwrap_err();
        let e = in_file(path, Error::Json(json));
        assert!(
            matches!(&e, Error::Format { path: p, .. } if p == path),
            "{e:?}"
        );
    }
}
