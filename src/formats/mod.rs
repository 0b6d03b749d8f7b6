//! The file formats the crate reads from untrusted input, each with its limits
//! ([`crate::limits`]) checked before anything of a claimed size is allocated: zip archives
//! (npz, `.pth`), `.npy` arrays and JSON documents. The weight formats built on them live in
//! [`crate::model::weights`].
//!
//! Nothing here panics on any input, and nothing recurses over input data.

pub(crate) mod json;
pub(crate) mod npy;
pub(crate) mod zip;

use crate::error::{Error, ErrorKind, Result};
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

/// `e` as an error about the file `path`: limit, I/O and format errors already say which
/// input they concern and are kept; an input error (invalid values in a well-formed file) stays
/// one, its message prefixed with the file; any other error becomes an [`Error::Format`] of it.
pub(crate) fn in_file(path: &Path, e: Error) -> Error {
    if let Error::Json(_) = e {
        // A JSON error does not name its file.
        return Error::format(path, e);
    }
    match e.kind() {
        ErrorKind::Limit | ErrorKind::Io | ErrorKind::Format => e,
        // Invalid values in a well-formed file stay input errors, named with the file.
        ErrorKind::Input => Error::Invalid(format!("{}: {e}", path.display())),
        _ => Error::format(path, e),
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
