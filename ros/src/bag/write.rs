//! Writing an MCAP file: [`BagWriter`].

use super::read::{Channel, Metadata, Schema};
use jam::{Error, Result};
use std::collections::BTreeMap;
use std::io::{Seek, Write};
use std::path::PathBuf;

/// The chunk size the writer aims at (uncompressed bytes): 1 MiB, the `mcap` crate's default.
pub const CHUNK_BYTES: u64 = 1 << 20;

/// The zstd level of every chunk (zstd's default).
pub const ZSTD_LEVEL: u32 = 3;

/// The profile of a rosbag2 file (what rosbag2 and rosbags expect).
pub const ROS2_PROFILE: &str = "ros2";

/// Writes an MCAP file the same way every time: the profile asked for, zstd chunks of
/// [`CHUNK_BYTES`] at level [`ZSTD_LEVEL`] compressed on the calling thread, message and chunk
/// indexes, statistics and the summary with its offsets, CRCs throughout — and nothing that
/// depends on the clock or the machine, so that the same records in the same order give the
/// same bytes.
pub struct BagWriter<W: Write + Seek> {
    writer: mcap::Writer<W>,
    path: PathBuf,
}

impl BagWriter<std::io::BufWriter<std::fs::File>> {
    /// Creates (or truncates) the file `path`, of MCAP profile `profile` ([`ROS2_PROFILE`]
    /// for a rosbag2 file).
    pub fn create(path: impl Into<PathBuf>, profile: &str) -> Result<Self> {
        let path = path.into();
        let file = std::fs::File::create(&path).map_err(|e| Error::io(&path, e))?;
        BagWriter::new(std::io::BufWriter::new(file), path, profile)
    }
}

impl<W: Write + Seek> BagWriter<W> {
    /// Writes MCAP of profile `profile` to `sink`; `path` names it in errors.
    pub fn new(sink: W, path: impl Into<PathBuf>, profile: &str) -> Result<Self> {
        let path = path.into();
        let options = mcap::WriteOptions::new()
            .profile(profile)
            .library(concat!("jam-ros ", env!("CARGO_PKG_VERSION")))
            .compression(Some(mcap::Compression::Zstd))
            .compression_level(ZSTD_LEVEL)
            .compression_threads(0)
            .chunk_size(Some(CHUNK_BYTES));
        let writer = options.create(sink).map_err(|e| mcap_error(&path, e))?;
        Ok(BagWriter { writer, path })
    }

    /// Adds `schema` under its own id.
    pub fn add_schema(&mut self, schema: &Schema) -> Result<()> {
        self.writer
            .add_schema_with_id(schema.id, &schema.name, &schema.encoding, &schema.data)
            .map_err(|e| mcap_error(&self.path, e))?;
        Ok(())
    }

    /// Adds `channel` under its own id (its schema added first).
    pub fn add_channel(&mut self, channel: &Channel) -> Result<()> {
        self.writer
            .add_channel_with_id(
                channel.id,
                channel.schema_id,
                &channel.topic,
                &channel.message_encoding,
                &channel.metadata,
            )
            .map_err(|e| mcap_error(&self.path, e))?;
        Ok(())
    }

    /// Adds a schema under the first free id (or the id of an identical one) and returns it.
    pub fn new_schema(&mut self, name: &str, encoding: &str, data: &[u8]) -> Result<u16> {
        self.writer
            .add_schema(name, encoding, data)
            .map_err(|e| mcap_error(&self.path, e))
    }

    /// Adds a channel under the first free id and returns it.
    pub fn new_channel(
        &mut self,
        schema_id: u16,
        topic: &str,
        encoding: &str,
        metadata: &BTreeMap<String, String>,
    ) -> Result<u16> {
        self.writer
            .add_channel(schema_id, topic, encoding, metadata)
            .map_err(|e| mcap_error(&self.path, e))
    }

    /// Writes a message on the channel `channel_id` (added before).
    pub fn write(
        &mut self,
        channel_id: u16,
        sequence: u32,
        log_time: u64,
        publish_time: u64,
        data: &[u8],
    ) -> Result<()> {
        let header = mcap::records::MessageHeader {
            channel_id,
            sequence,
            log_time,
            publish_time,
        };
        self.writer
            .write_to_known_channel(&header, data)
            .map_err(|e| mcap_error(&self.path, e))
    }

    /// Writes a metadata record.
    pub fn write_metadata(&mut self, metadata: &Metadata) -> Result<()> {
        let record = mcap::records::Metadata {
            name: metadata.name.clone(),
            metadata: metadata.metadata.clone(),
        };
        self.writer
            .write_metadata(&record)
            .map_err(|e| mcap_error(&self.path, e))
    }

    /// Ends the file (the summary section and the footer) and returns the sink, flushed.
    pub fn finish(mut self) -> Result<W> {
        self.writer
            .finish()
            .map_err(|e| mcap_error(&self.path, e))?;
        let mut sink = self.writer.into_inner();
        sink.flush().map_err(|e| Error::io(&self.path, e))?;
        Ok(sink)
    }
}

/// An error of the `mcap` writer as the crate's error: I/O as [`Error::Io`], the rest (a bug
/// here: conflicting or unknown ids) as [`Error::Format`].
fn mcap_error(path: &std::path::Path, e: mcap::McapError) -> Error {
    match e {
        mcap::McapError::Io(e) => Error::io(path, e),
        e => Error::Format {
            path: path.to_path_buf(),
            message: format!("writing MCAP: {e}"),
        },
    }
}
