//! Reading an MCAP file record by record: [`BagReader`].

use jam::limits::BAG_MAX_RECORD_BYTES;
use jam::{Error, Result};
use mcap::sans_io::linear_reader::{LinearReadEvent, LinearReader, LinearReaderOptions};
use std::collections::BTreeMap;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Bytes read from the source at once (the reader asks for more as it needs them, so a length
/// that lies about what follows never allocates more than the file holds).
const READ_BLOCK: usize = 1 << 20;

/// An MCAP schema record.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Schema {
    /// Its id (never 0: channels without a schema name id 0).
    pub id: u16,
    /// The type name (`pkg/msg/Name` in a rosbag2 file).
    pub name: String,
    /// How `data` describes the type (`ros2msg` in a rosbag2 file).
    pub encoding: String,
    /// The type description (for `ros2msg`: the `.msg` text with its dependencies).
    pub data: Vec<u8>,
}

/// An MCAP channel record: one topic's messages.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Channel {
    /// Its id.
    pub id: u16,
    /// The schema's id, 0 for none.
    pub schema_id: u16,
    /// The topic (`/a/b`).
    pub topic: String,
    /// How messages are encoded (`cdr` in a rosbag2 file).
    pub message_encoding: String,
    /// Channel metadata (rosbag2 writes the QoS profiles there).
    pub metadata: BTreeMap<String, String>,
}

/// An MCAP message record.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BagMessage {
    /// The channel it was logged on.
    pub channel: Arc<Channel>,
    /// The publisher's sequence number (rosbag2 writes 0).
    pub sequence: u32,
    /// When it was logged (ns since the epoch).
    pub log_time: u64,
    /// When it was published (ns since the epoch).
    pub publish_time: u64,
    /// The payload (for `cdr`: the encapsulation header, then the fields).
    pub data: Vec<u8>,
}

/// An MCAP metadata record.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Metadata {
    /// Its name (rosbag2 writes one named `rosbag2`).
    pub name: String,
    /// Its key-value pairs.
    pub metadata: BTreeMap<String, String>,
}

/// One record of interest of an MCAP file, in file order.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum BagRecord {
    /// The file's header (always first).
    Header {
        /// The profile (`ros2` for a rosbag2 file).
        profile: String,
        /// The library that wrote it.
        library: String,
    },
    /// A schema, when first seen (the summary section's copies are checked, not repeated).
    Schema(Arc<Schema>),
    /// A channel, when first seen (likewise).
    Channel(Arc<Channel>),
    /// A message.
    Message(BagMessage),
    /// A metadata record.
    Metadata(Metadata),
    /// An attachment (its content is not read).
    Attachment {
        /// Its name.
        name: String,
    },
}

/// Reads an MCAP file (uncompressed, lz4 or zstd chunks, or no chunks) record by record,
/// checking as it goes: the magic, every record's framing and length (at most
/// [`jam::limits::BAG_MAX_RECORD_BYTES`], a chunk included, before it is buffered), each
/// chunk's sizes (the compressed one within the chunk, the uncompressed one what it holds) and
/// CRC, the data section's and summary's CRCs, that each channel's schema and each message's
/// channel came first, and that records repeating an id repeat its content. A breach is an
/// [`Error::Format`] (or [`Error::Limit`]) naming the file and how far it was read; the
/// reader then ends. The `mcap` crate frames the file; chunks are taken apart here.
///
/// ```no_run
/// use jam_ros::bag::{BagReader, BagRecord};
/// for record in BagReader::open("in.mcap")? {
///     if let BagRecord::Message(m) = record? {
///         println!("{} {} bytes at {}", m.channel.topic, m.data.len(), m.log_time);
///     }
/// }
/// # Ok::<(), jam::Error>(())
/// ```
pub struct BagReader<R: Read = std::fs::File> {
    source: R,
    path: PathBuf,
    reader: LinearReader,
    /// Bytes of the source read so far.
    offset: u64,
    schemas: BTreeMap<u16, Arc<Schema>>,
    channels: BTreeMap<u16, Arc<Channel>>,
    header_seen: bool,
    done: bool,
    /// The records of the chunk being read, and where the next one starts.
    chunk: Option<(Vec<u8>, usize)>,
}

impl BagReader<std::fs::File> {
    /// Opens the MCAP file `path`.
    pub fn open(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let file = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
        Ok(BagReader::new(file, path))
    }
}

impl<R: Read> BagReader<R> {
    /// Reads MCAP bytes from `source`; `path` names it in errors.
    pub fn new(source: R, path: impl Into<PathBuf>) -> Self {
        let options = LinearReaderOptions::default()
            .with_emit_chunks(true)
            .with_validate_data_section_crc(true)
            .with_validate_summary_section_crc(true)
            .with_record_length_limit(BAG_MAX_RECORD_BYTES as usize);
        BagReader {
            source,
            path: path.into(),
            reader: LinearReader::new_with_options(options),
            offset: 0,
            schemas: BTreeMap::new(),
            channels: BTreeMap::new(),
            header_seen: false,
            done: false,
            chunk: None,
        }
    }

    /// The file's name, as errors give it.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The schemas seen so far, by id.
    pub fn schemas(&self) -> &BTreeMap<u16, Arc<Schema>> {
        &self.schemas
    }

    /// The channels seen so far, by id.
    pub fn channels(&self) -> &BTreeMap<u16, Arc<Channel>> {
        &self.channels
    }

    fn too_large(&self, what: String, value: u64) -> Error {
        Error::Limit {
            name: "BAG_MAX_RECORD_BYTES",
            what: format!("{what} (bytes; {} bytes of the file read)", self.offset),
            input: self.path.display().to_string(),
            value,
            limit: BAG_MAX_RECORD_BYTES,
        }
    }

    fn format(&self, message: impl std::fmt::Display) -> Error {
        Error::Format {
            path: self.path.clone(),
            message: format!("MCAP, {} bytes read: {message}", self.offset),
        }
    }

    /// The next record of interest; `None` at the end of a complete file.
    pub fn next_record(&mut self) -> Result<Option<BagRecord>> {
        if self.done {
            return Ok(None);
        }
        let result = self.advance();
        if !matches!(result, Ok(Some(_))) {
            self.done = true;
        }
        result
    }

    fn advance(&mut self) -> Result<Option<BagRecord>> {
        loop {
            if let Some((records, at)) = &mut self.chunk {
                match next_in_chunk(records, at) {
                    Ok(Some(parsed)) => {
                        if let Some(record) = self.accept(parsed)? {
                            return Ok(Some(record));
                        }
                        continue;
                    }
                    Ok(None) => self.chunk = None,
                    Err(e) => return Err(self.format(e)),
                }
            }
            let parsed = match self.reader.next_event() {
                None => {
                    if !self.header_seen {
                        return Err(self.format("the file has no header record"));
                    }
                    return Ok(None);
                }
                Some(Err(e)) => {
                    let message = match e {
                        mcap::McapError::UnexpectedEof => {
                            "the file ends inside a record (truncated?)".to_string()
                        }
                        mcap::McapError::RecordTooLarge { opcode, len } => {
                            return Err(
                                self.too_large(format!("the length of record {opcode:#04x}"), len)
                            );
                        }
                        e => e.to_string(),
                    };
                    return Err(self.format(message));
                }
                Some(Ok(LinearReadEvent::ReadRequest(n))) => {
                    let want = n.clamp(1, READ_BLOCK);
                    let buf = self.reader.insert(want);
                    let got =
                        read_some(&mut self.source, buf).map_err(|e| Error::io(&self.path, e))?;
                    self.reader.notify_read(got);
                    self.offset += got as u64;
                    continue;
                }
                Some(Ok(LinearReadEvent::Record {
                    opcode: op::CHUNK,
                    data,
                })) => match unchunk(data) {
                    Ok(records) => {
                        self.chunk = Some((records, 0));
                        continue;
                    }
                    Err(Unchunk::Format(e)) => return Err(self.format(format!("a chunk: {e}"))),
                    Err(Unchunk::TooLarge(len)) => {
                        return Err(self.too_large("the uncompressed size of a chunk".into(), len));
                    }
                },
                Some(Ok(LinearReadEvent::Record { opcode, data })) => parse(opcode, data),
            };
            let parsed = parsed.map_err(|e| self.format(e))?;
            if let Some(record) = self.accept(parsed)? {
                return Ok(Some(record));
            }
        }
    }

    /// Checks a parsed record against what came before; `None` for a repeat or one of no
    /// interest.
    fn accept(&mut self, parsed: Parsed) -> Result<Option<BagRecord>> {
        if !self.header_seen && !matches!(parsed, Parsed::Header { .. }) {
            return Err(self.format("the first record is not a header"));
        }
        Ok(match parsed {
            Parsed::Header { profile, library } => {
                if self.header_seen {
                    return Err(self.format("a second header record"));
                }
                self.header_seen = true;
                Some(BagRecord::Header { profile, library })
            }
            Parsed::Schema(schema) => {
                if schema.id == 0 {
                    return Err(self.format(format!(
                        "schema `{}` has id 0 (reserved for no schema)",
                        schema.name
                    )));
                }
                match self.schemas.get(&schema.id) {
                    Some(known) if **known == schema => None,
                    Some(known) => {
                        return Err(self.format(format!(
                            "schema {} is `{}` and again `{}` with other content",
                            schema.id, known.name, schema.name
                        )));
                    }
                    None => {
                        let schema = Arc::new(schema);
                        self.schemas.insert(schema.id, schema.clone());
                        Some(BagRecord::Schema(schema))
                    }
                }
            }
            Parsed::Channel(channel) => {
                if channel.schema_id != 0 && !self.schemas.contains_key(&channel.schema_id) {
                    return Err(self.format(format!(
                        "channel {} (`{}`) names schema {}, not defined before it",
                        channel.id, channel.topic, channel.schema_id
                    )));
                }
                match self.channels.get(&channel.id) {
                    Some(known) if **known == channel => None,
                    Some(known) => {
                        return Err(self.format(format!(
                            "channel {} is `{}` and again `{}` with other content",
                            channel.id, known.topic, channel.topic
                        )));
                    }
                    None => {
                        let channel = Arc::new(channel);
                        self.channels.insert(channel.id, channel.clone());
                        Some(BagRecord::Channel(channel))
                    }
                }
            }
            Parsed::Message {
                channel_id,
                sequence,
                log_time,
                publish_time,
                data,
            } => {
                let Some(channel) = self.channels.get(&channel_id) else {
                    return Err(self.format(format!(
                        "a message (log time {log_time} ns) on channel {channel_id}, not defined \
                         before it"
                    )));
                };
                Some(BagRecord::Message(BagMessage {
                    channel: channel.clone(),
                    sequence,
                    log_time,
                    publish_time,
                    data,
                }))
            }
            Parsed::Metadata(m) => Some(BagRecord::Metadata(m)),
            Parsed::Attachment { name } => Some(BagRecord::Attachment { name }),
            Parsed::Other => None,
        })
    }
}

impl<R: Read> Iterator for BagReader<R> {
    type Item = Result<BagRecord>;

    fn next(&mut self) -> Option<Result<BagRecord>> {
        self.next_record().transpose()
    }
}

/// Reads into `buf` what the source has (0 at its end), retrying interrupted reads.
fn read_some(source: &mut impl Read, buf: &mut [u8]) -> std::io::Result<usize> {
    loop {
        match source.read(buf) {
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            other => return other,
        }
    }
}

/// A record's content, owned.
enum Parsed {
    Header {
        profile: String,
        library: String,
    },
    Schema(Schema),
    Channel(Channel),
    Message {
        channel_id: u16,
        sequence: u32,
        log_time: u64,
        publish_time: u64,
        data: Vec<u8>,
    },
    Metadata(Metadata),
    Attachment {
        name: String,
    },
    Other,
}

/// MCAP opcodes of the records read here (the reader itself handles chunks, the data end and
/// the footer).
mod op {
    pub const HEADER: u8 = 0x01;
    pub const CHUNK: u8 = 0x06;
    pub const SCHEMA: u8 = 0x03;
    pub const CHANNEL: u8 = 0x04;
    pub const MESSAGE: u8 = 0x05;
    pub const ATTACHMENT: u8 = 0x09;
    pub const METADATA: u8 = 0x0C;
}

/// Why a chunk could not be taken apart.
enum Unchunk {
    Format(String),
    /// It claims more uncompressed bytes than a record may have.
    TooLarge(u64),
}

/// The records of the chunk of body `data`: its compressed size checked against the chunk,
/// its records decompressed (lz4 or zstd frames, or none) to exactly its uncompressed size
/// (at most [`BAG_MAX_RECORD_BYTES`], never more read), their CRC checked when it is not 0.
fn unchunk(data: &[u8]) -> std::result::Result<Vec<u8>, Unchunk> {
    let mut f = Fields { data, at: 0 };
    let format = Unchunk::Format;
    let _start = f.u64("chunk start time").map_err(format)?;
    let _end = f.u64("chunk end time").map_err(format)?;
    let size = f.u64("chunk uncompressed size").map_err(format)?;
    let crc = f.u32("chunk uncompressed CRC").map_err(format)?;
    let compression = f.string("chunk compression").map_err(format)?;
    let compressed_size = f.u64("chunk compressed size").map_err(format)?;
    let left = (data.len() - f.at) as u64;
    if compressed_size > left {
        return Err(format(format!(
            "its compressed size {compressed_size} is more than the {left} bytes it holds"
        )));
    }
    if size > BAG_MAX_RECORD_BYTES {
        return Err(Unchunk::TooLarge(size));
    }
    let compressed = f
        .bytes(compressed_size as usize, "chunk records")
        .map_err(format)?;
    let mut records = Vec::new();
    // One byte more than claimed is read, to tell a chunk holding more from one that does not.
    let limit = size + 1;
    let read = match compression.as_str() {
        "" => {
            records.extend_from_slice(compressed);
            Ok(())
        }
        "zstd" => zstd::stream::read::Decoder::new(compressed)
            .and_then(|d| d.take(limit).read_to_end(&mut records).map(drop)),
        "lz4" => lz4::Decoder::new(compressed)
            .and_then(|d| d.take(limit).read_to_end(&mut records).map(drop)),
        other => return Err(format(format!("unknown compression `{other}`"))),
    };
    read.map_err(|e| format(format!("{compression} decompression: {e}")))?;
    if records.len() as u64 != size {
        return Err(format(format!(
            "it holds {}{} bytes of records, its header says {size}",
            if records.len() as u64 > size {
                "more than "
            } else {
                ""
            },
            records.len().min(size as usize)
        )));
    }
    if crc != 0 {
        let found = crc32fast::hash(&records);
        if found != crc {
            return Err(format(format!(
                "CRC {found:08x} of its records, its header says {crc:08x}"
            )));
        }
    }
    Ok(records)
}

/// The next record of a chunk's `records` from `*at` (then past it); `None` at their end.
fn next_in_chunk(records: &[u8], at: &mut usize) -> std::result::Result<Option<Parsed>, String> {
    if *at == records.len() {
        return Ok(None);
    }
    let mut f = Fields {
        data: records,
        at: *at,
    };
    let opcode = f.array::<1>("a chunk's record opcode")?[0];
    let len = f.u64("a chunk's record length")?;
    let left = (records.len() - f.at) as u64;
    if len > left {
        return Err(format!(
            "a record (opcode {opcode:#04x}) in a chunk claims {len} bytes, {left} left"
        ));
    }
    if opcode == op::CHUNK {
        return Err("a chunk inside a chunk".into());
    }
    let body = f.bytes(len as usize, "a chunk's record")?;
    *at = f.at;
    parse(opcode, body).map(Some)
}

/// The record `opcode` of body `data`; every length is checked against the bytes there.
fn parse(opcode: u8, data: &[u8]) -> std::result::Result<Parsed, String> {
    let mut f = Fields { data, at: 0 };
    let parsed = match opcode {
        op::HEADER => Parsed::Header {
            profile: f.string("header profile")?,
            library: f.string("header library")?,
        },
        op::SCHEMA => {
            let id = f.u16("schema id")?;
            let name = f.string("schema name")?;
            let encoding = f.string("schema encoding")?;
            let len = f.u32("schema data length")? as usize;
            let data = f.bytes(len, "schema data")?.to_vec();
            Parsed::Schema(Schema {
                id,
                name,
                encoding,
                data,
            })
        }
        op::CHANNEL => Parsed::Channel(Channel {
            id: f.u16("channel id")?,
            schema_id: f.u16("channel schema id")?,
            topic: f.string("channel topic")?,
            message_encoding: f.string("channel message encoding")?,
            metadata: f.map("channel metadata")?,
        }),
        op::MESSAGE => Parsed::Message {
            channel_id: f.u16("message channel id")?,
            sequence: f.u32("message sequence")?,
            log_time: f.u64("message log time")?,
            publish_time: f.u64("message publish time")?,
            data: f.rest().to_vec(),
        },
        op::METADATA => Parsed::Metadata(Metadata {
            name: f.string("metadata name")?,
            metadata: f.map("metadata")?,
        }),
        op::ATTACHMENT => {
            let _log_time = f.u64("attachment log time")?;
            let _create_time = f.u64("attachment create time")?;
            Parsed::Attachment {
                name: f.string("attachment name")?,
            }
        }
        _ => Parsed::Other,
    };
    Ok(parsed)
}

/// A record's fields, read in order, each length checked against what is left.
struct Fields<'a> {
    data: &'a [u8],
    at: usize,
}

impl<'a> Fields<'a> {
    fn bytes(&mut self, n: usize, what: &str) -> std::result::Result<&'a [u8], String> {
        let left = self.data.len() - self.at;
        if n > left {
            return Err(format!(
                "record too short: {what} needs {n} bytes, {left} left"
            ));
        }
        let out = &self.data[self.at..self.at + n];
        self.at += n;
        Ok(out)
    }

    fn array<const N: usize>(&mut self, what: &str) -> std::result::Result<[u8; N], String> {
        let mut out = [0; N];
        out.copy_from_slice(self.bytes(N, what)?);
        Ok(out)
    }

    fn u16(&mut self, what: &str) -> std::result::Result<u16, String> {
        Ok(u16::from_le_bytes(self.array(what)?))
    }

    fn u32(&mut self, what: &str) -> std::result::Result<u32, String> {
        Ok(u32::from_le_bytes(self.array(what)?))
    }

    fn u64(&mut self, what: &str) -> std::result::Result<u64, String> {
        Ok(u64::from_le_bytes(self.array(what)?))
    }

    fn string(&mut self, what: &str) -> std::result::Result<String, String> {
        let len = self.u32(what)? as usize;
        let bytes = self.bytes(len, what)?;
        String::from_utf8(bytes.to_vec()).map_err(|_| format!("{what} is not UTF-8"))
    }

    fn map(&mut self, what: &str) -> std::result::Result<BTreeMap<String, String>, String> {
        let len = self.u32(what)? as usize;
        let mut inner = Fields {
            data: self.bytes(len, what)?,
            at: 0,
        };
        let mut out = BTreeMap::new();
        while inner.at < inner.data.len() {
            let key = inner.string(what)?;
            let value = inner.string(what)?;
            if out.insert(key.clone(), value).is_some() {
                return Err(format!("{what}: key `{key}` appears twice"));
            }
        }
        Ok(out)
    }

    fn rest(&mut self) -> &'a [u8] {
        let out = &self.data[self.at..];
        self.at = self.data.len();
        out
    }
}
