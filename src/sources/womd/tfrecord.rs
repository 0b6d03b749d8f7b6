//! Streaming TFRecord reader.
//!
//! A TFRecord file is a sequence of records, each framed as
//! `u64 length (LE) | u32 masked_crc32c(length bytes) | data | u32 masked_crc32c(data)`,
//! with `masked(crc) = ((crc >> 15) | (crc << 17)) + 0xa282ead8` (mod 2^32). The reader yields
//! one record at a time (memory is bounded by [`MAX_TFRECORD_RECORD_BYTES`]) and verifies both
//! checksums.
//!
//! What ends the stream and what does not:
//! - a broken header (length checksum mismatch) or a truncated record ends it, after one
//!   error: once the framing is broken nothing after it can be trusted;
//! - a record whose length is intact but whose data is not (data checksum mismatch), or whose
//!   length is over [`MAX_TFRECORD_RECORD_BYTES`], is skipped: it yields one error naming the
//!   record's index and byte offset (the oversized one without being read into memory), and
//!   reading goes on with the next record, whose position the intact length gives.

use crate::error::{Error, Result};
use crate::limits::{MAX_TFRECORD_RECORD_BYTES, check};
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
///
/// Each item is one record: its bytes, or the error that made it unreadable. The item count
/// matches the records: the `i`-th item is record `i`, whether it was read or skipped.
pub struct TfRecordReader<R> {
    reader: R,
    path: PathBuf,
    /// Index of the next record.
    index: usize,
    /// Byte offset of the next record.
    offset: u64,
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

/// Why a record could not be read.
enum Failure {
    /// The framing is broken: nothing after it can be read.
    Fatal(Error),
    /// Only this record is lost; the next one starts where its intact length says.
    Skipped(Error),
}

impl<R: Read> TfRecordReader<R> {
    /// Wraps `reader`; `path` names the stream in errors.
    pub fn new(reader: R, path: impl Into<PathBuf>) -> Self {
        TfRecordReader {
            reader,
            path: path.into(),
            index: 0,
            offset: 0,
            failed: false,
        }
    }

    /// The current record, as errors name it.
    fn record_name(&self, start: u64) -> String {
        format!("TFRecord record {} at byte offset {start}", self.index)
    }

    fn error(&self, start: u64, message: impl std::fmt::Display) -> Error {
        Error::format(
            &self.path,
            format!("{}: {message}", self.record_name(start)),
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
        self.offset += filled as u64;
        Ok(filled)
    }

    /// Reads the next record; `Ok(None)` at a clean end of file.
    fn next_record(&mut self) -> Result<Option<Vec<u8>>, Failure> {
        let start = self.offset;
        let mut header = [0u8; 12];
        let got = self.read_full(&mut header).map_err(Failure::Fatal)?;
        if got == 0 {
            return Ok(None);
        }
        if got < header.len() {
            return Err(Failure::Fatal(self.error(
                start,
                format!("truncated header: {got} of 12 bytes before end of file"),
            )));
        }
        let (len_bytes, crc_bytes) = header.split_at(8);
        let expected = u32::from_le_bytes([crc_bytes[0], crc_bytes[1], crc_bytes[2], crc_bytes[3]]);
        if masked_crc32c(len_bytes) != expected {
            return Err(Failure::Fatal(
                self.error(start, "length checksum mismatch (corrupted header)"),
            ));
        }
        let mut len8 = [0u8; 8];
        len8.copy_from_slice(len_bytes);
        let len = u64::from_le_bytes(len8);

        let within_limit = check(
            "MAX_TFRECORD_RECORD_BYTES",
            MAX_TFRECORD_RECORD_BYTES,
            "record length (bytes)",
            format!("{}: {}", self.path.display(), self.record_name(start)),
            len,
        );
        if let Err(limit) = within_limit {
            // The length is intact, so the next record starts after this one's data and data
            // checksum: stream past them without keeping them. If the file ends first, the
            // stream ends with this error.
            let want = len.saturating_add(4);
            let skipped = std::io::copy(&mut (&mut self.reader).take(want), &mut std::io::sink())
                .map_err(|e| Failure::Fatal(Error::io(&self.path, e)))?;
            self.offset += skipped;
            return Err(if skipped < want {
                Failure::Fatal(limit)
            } else {
                Failure::Skipped(limit)
            });
        }

        // `take` + `read_to_end` grows the buffer as bytes arrive, so a length that the file
        // cannot back never allocates more than the file holds.
        let mut data = Vec::new();
        let read = (&mut self.reader)
            .take(len)
            .read_to_end(&mut data)
            .map_err(|e| Failure::Fatal(Error::io(&self.path, e)))?;
        self.offset += read as u64;
        if (read as u64) < len {
            return Err(Failure::Fatal(self.error(
                start,
                format!("truncated data: {read} of {len} bytes before end of file"),
            )));
        }
        let mut footer = [0u8; 4];
        let got = self.read_full(&mut footer).map_err(Failure::Fatal)?;
        if got < footer.len() {
            return Err(Failure::Fatal(self.error(
                start,
                format!("truncated data checksum: {got} of 4 bytes before end of file"),
            )));
        }
        if masked_crc32c(&data) != u32::from_le_bytes(footer) {
            return Err(Failure::Skipped(self.error(
                start,
                format!(
                    "data checksum mismatch ({len} bytes; corrupted record): skipped, reading \
                     goes on with the next record"
                ),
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
            Err(Failure::Skipped(e)) => {
                self.index += 1;
                Some(Err(e))
            }
            Err(Failure::Fatal(e)) => {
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
