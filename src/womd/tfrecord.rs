//! Streaming TFRecord reader.
//!
//! A TFRecord file is a sequence of records, each framed as
//! `u64 length (LE) | u32 masked_crc32c(length bytes) | data | u32 masked_crc32c(data)`,
//! with `masked(crc) = ((crc >> 15) | (crc << 17)) + 0xa282ead8` (mod 2^32). The reader yields
//! one record at a time (memory is bounded by the largest record), verifies both checksums, and
//! stops after the first error: once the framing is broken nothing after it can be trusted.

use crate::error::{Error, Result};
use std::fs::File;
use std::io::{BufReader, ErrorKind, Read};
use std::path::{Path, PathBuf};

/// TFRecord's checksum mask: rotate right by 15 bits and add a constant.
pub fn masked_crc32c(bytes: &[u8]) -> u32 {
    let crc = crc32c::crc32c(bytes);
    crc.rotate_right(15).wrapping_add(0xa282_ead8)
}

/// An iterator over the records of a TFRecord stream. Build it with [`TfRecordReader::open`]
/// (a file) or [`TfRecordReader::new`] (any reader; `path` is only used in error messages).
pub struct TfRecordReader<R> {
    reader: R,
    path: PathBuf,
    index: usize,
    failed: bool,
}

impl TfRecordReader<BufReader<File>> {
    /// Opens `path` for streaming.
    pub fn open(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let file = File::open(path).map_err(|e| Error::io(path, e))?;
        Ok(Self::new(BufReader::new(file), path))
    }
}

impl<R: Read> TfRecordReader<R> {
    /// Wraps `reader`; `path` names the stream in errors.
    pub fn new(reader: R, path: impl Into<PathBuf>) -> Self {
        TfRecordReader {
            reader,
            path: path.into(),
            index: 0,
            failed: false,
        }
    }

    fn error(&self, message: impl std::fmt::Display) -> Error {
        Error::format(
            &self.path,
            format!("TFRecord record {}: {message}", self.index),
        )
    }

    /// Fills `buf` completely; returns how many bytes were read before end of file.
    fn read_full(&mut self, buf: &mut [u8]) -> Result<usize> {
        let mut filled = 0;
        while filled < buf.len() {
            match self.reader.read(&mut buf[filled..]) {
                Ok(0) => break,
                Ok(n) => filled += n,
                Err(e) if e.kind() == ErrorKind::Interrupted => {}
                Err(e) => return Err(Error::io(&self.path, e)),
            }
        }
        Ok(filled)
    }

    /// Reads the next record; `Ok(None)` at a clean end of file.
    fn next_record(&mut self) -> Result<Option<Vec<u8>>> {
        let mut header = [0u8; 12];
        let got = self.read_full(&mut header)?;
        if got == 0 {
            return Ok(None);
        }
        if got < header.len() {
            return Err(self.error(format!(
                "truncated header: {got} of 12 bytes before end of file"
            )));
        }
        let (len_bytes, crc_bytes) = header.split_at(8);
        let expected = u32::from_le_bytes([crc_bytes[0], crc_bytes[1], crc_bytes[2], crc_bytes[3]]);
        if masked_crc32c(len_bytes) != expected {
            return Err(self.error("length checksum mismatch (corrupted header)"));
        }
        let mut len8 = [0u8; 8];
        len8.copy_from_slice(len_bytes);
        let len = u64::from_le_bytes(len8);

        // `take` + `read_to_end` grows the buffer as bytes arrive, so a length that the file
        // cannot back never allocates more than the file holds.
        let mut data = Vec::new();
        let read = (&mut self.reader)
            .take(len)
            .read_to_end(&mut data)
            .map_err(|e| Error::io(&self.path, e))?;
        if (read as u64) < len {
            return Err(self.error(format!(
                "truncated data: {read} of {len} bytes before end of file"
            )));
        }
        let mut footer = [0u8; 4];
        let got = self.read_full(&mut footer)?;
        if got < footer.len() {
            return Err(self.error(format!(
                "truncated data checksum: {got} of 4 bytes before end of file"
            )));
        }
        if masked_crc32c(&data) != u32::from_le_bytes(footer) {
            return Err(self.error(format!(
                "data checksum mismatch ({len} bytes; corrupted record)"
            )));
        }
        Ok(Some(data))
    }
}

impl<R: Read> Iterator for TfRecordReader<R> {
    type Item = Result<Vec<u8>>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.failed {
            return None;
        }
        match self.next_record() {
            Ok(Some(data)) => {
                self.index += 1;
                Some(Ok(data))
            }
            Ok(None) => None,
            Err(e) => {
                self.failed = true;
                Some(Err(e))
            }
        }
    }
}

/// Frames `data` as one TFRecord record (for writing test files and tools).
pub fn encode_record(data: &[u8]) -> Vec<u8> {
    let len = (data.len() as u64).to_le_bytes();
    let mut out = Vec::with_capacity(data.len() + 16);
    out.extend_from_slice(&len);
    out.extend_from_slice(&masked_crc32c(&len).to_le_bytes());
    out.extend_from_slice(data);
    out.extend_from_slice(&masked_crc32c(data).to_le_bytes());
    out
}
