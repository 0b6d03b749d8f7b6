//! A zip archive reader for npz and `.pth` files: the central directory (zip64 included),
//! stored and deflated entries, CRC-checked.
//!
//! What an archive claims is checked before it is believed: the directory and every entry
//! must lie inside the file, entries may not overlap (the trick of zip bombs that reuse one
//! compressed block), a deflated entry may not claim more than deflate can encode
//! ([`limits::ZIP_MAX_DEFLATE_RATIO`]) and is inflated to exactly its claimed size, no
//! further. Encrypted, multi-disk and other-method entries are refused.

use super::Cursor;
use crate::error::{Error, Result};
use crate::limits;
use std::borrow::Cow;
use std::collections::HashMap;
use std::io::Read;

const EOCD_SIGNATURE: u32 = 0x0605_4b50;
const ZIP64_LOCATOR_SIGNATURE: u32 = 0x0706_4b50;
const ZIP64_EOCD_SIGNATURE: u32 = 0x0606_4b50;
const CENTRAL_SIGNATURE: u32 = 0x0201_4b50;
const LOCAL_SIGNATURE: u32 = 0x0403_4b50;
const EOCD_LEN: usize = 22;
const LOCAL_HEADER_LEN: u64 = 30;
const ZIP64_EXTRA_ID: u16 = 0x0001;
/// Stored (no compression).
const METHOD_STORED: u16 = 0;
/// Deflate.
const METHOD_DEFLATE: u16 = 8;

/// One file in the archive, as its central directory describes it.
#[derive(Clone, Debug)]
pub(crate) struct Entry {
    /// The entry's name (path inside the archive).
    pub name: String,
    method: u16,
    crc: u32,
    compressed: u64,
    /// The uncompressed size.
    pub size: u64,
    /// Where the entry's data begins in the archive.
    data_start: u64,
}

/// A parsed zip archive over the bytes of a whole file.
pub(crate) struct Archive<'a> {
    bytes: &'a [u8],
    entries: Vec<Entry>,
    by_name: HashMap<String, usize>,
    /// The input named in errors (a file path, or a description).
    source: String,
}

fn err(source: &str, msg: impl std::fmt::Display) -> Error {
    Error::format(source, format!("zip archive: {msg}"))
}

/// The end-of-central-directory record: where the directory is and how many entries it has.
struct Directory {
    entries: u64,
    size: u64,
    offset: u64,
}

fn find_eocd(bytes: &[u8]) -> Option<usize> {
    // The record is 22 bytes plus a comment of at most 65 535 bytes, at the end of the file.
    let earliest = bytes.len().saturating_sub(EOCD_LEN + u16::MAX as usize);
    let last = bytes.len().checked_sub(EOCD_LEN)?;
    (earliest..=last)
        .rev()
        .find(|&i| bytes[i..i + 4] == EOCD_SIGNATURE.to_le_bytes())
}

fn directory(bytes: &[u8], source: &str) -> Result<Directory> {
    let at = find_eocd(bytes).ok_or_else(|| {
        err(
            source,
            "no end-of-central-directory record (not a zip archive; a pre-1.6 PyTorch \
             checkpoint, which is a bare pickle, is not supported either)",
        )
    })?;
    let mut c = Cursor::new(&bytes[at + 4..]);
    let e = |m: String| err(source, m);
    let disk = c.u16("disk number").map_err(e)?;
    let cd_disk = c.u16("directory disk").map_err(e)?;
    let _disk_entries = c.u16("entries on this disk").map_err(e)?;
    let entries = c.u16("entries").map_err(e)?;
    let size = c.u32("directory size").map_err(e)?;
    let offset = c.u32("directory offset").map_err(e)?;
    if disk != 0 || cd_disk != 0 {
        return Err(err(source, "multi-disk archives are not supported"));
    }
    let mut dir = Directory {
        entries: entries.into(),
        size: size.into(),
        offset: offset.into(),
    };
    let zip64 = entries == u16::MAX || size == u32::MAX || offset == u32::MAX;
    if zip64 {
        // The zip64 locator sits just before the record and points at the zip64 record.
        let locator = at
            .checked_sub(20)
            .ok_or_else(|| err(source, "zip64 archive without its locator"))?;
        let mut c = Cursor::new(&bytes[locator..at]);
        if c.u32("zip64 locator").map_err(e)? != ZIP64_LOCATOR_SIGNATURE {
            return Err(err(source, "zip64 archive without its locator"));
        }
        let _disk = c.u32("zip64 disk").map_err(e)?;
        let record = c.u64("zip64 record offset").map_err(e)?;
        let record = usize::try_from(record)
            .ok()
            .filter(|&r| r < bytes.len())
            .ok_or_else(|| err(source, "the zip64 record lies outside the file"))?;
        let mut c = Cursor::new(&bytes[record..]);
        if c.u32("zip64 record").map_err(e)? != ZIP64_EOCD_SIGNATURE {
            return Err(err(source, "bad zip64 end-of-central-directory signature"));
        }
        // Record size, versions made by and needed, disk numbers, entries on this disk.
        c.take(8 + 2 + 2 + 4 + 4 + 8, "zip64 record").map_err(e)?;
        dir.entries = c.u64("zip64 entries").map_err(e)?;
        dir.size = c.u64("zip64 directory size").map_err(e)?;
        dir.offset = c.u64("zip64 directory offset").map_err(e)?;
    }
    Ok(dir)
}

/// Replaces the 0xFFFF_FFFF placeholders of a central header with the zip64 extra field's
/// values, in the order the format gives them: size, compressed size, local header offset.
fn apply_zip64(
    extra: &[u8],
    fields: [&mut u64; 3],
    placeholders: [bool; 3],
) -> std::result::Result<(), String> {
    let mut c = Cursor::new(extra);
    while c.remaining() >= 4 {
        let id = c.u16("extra field id")?;
        let len = c.u16("extra field length")?;
        let data = c.take(len.into(), "extra field")?;
        if id != ZIP64_EXTRA_ID {
            continue;
        }
        let mut d = Cursor::new(data);
        for (field, placeholder) in fields.into_iter().zip(placeholders) {
            if placeholder {
                *field = d.u64("zip64 extra field")?;
            }
        }
        return Ok(());
    }
    if placeholders.iter().any(|&p| p) {
        return Err("a zip64 size or offset without its zip64 extra field".into());
    }
    Ok(())
}

impl<'a> Archive<'a> {
    /// Parses the central directory of the archive `bytes`; `source` names it in errors.
    pub(crate) fn parse(bytes: &'a [u8], source: impl std::fmt::Display) -> Result<Self> {
        let source = source.to_string();
        let dir = directory(bytes, &source)?;
        limits::check(
            "ZIP_MAX_ENTRIES",
            limits::ZIP_MAX_ENTRIES,
            "the number of zip entries",
            &source,
            dir.entries,
        )?;
        let start = usize::try_from(dir.offset).ok();
        let end = dir.offset.checked_add(dir.size);
        let table = match (start, end) {
            (Some(start), Some(end)) if end <= bytes.len() as u64 => &bytes[start..end as usize],
            _ => return Err(err(&source, "the central directory lies outside the file")),
        };
        let mut c = Cursor::new(table);
        let mut entries = Vec::new();
        for i in 0..dir.entries {
            let e = |m: String| err(&source, format!("central directory entry {i}: {m}"));
            if c.u32("signature").map_err(e)? != CENTRAL_SIGNATURE {
                return Err(e("bad signature".into()));
            }
            c.take(4, "versions").map_err(e)?;
            let flags = c.u16("flags").map_err(e)?;
            let method = c.u16("method").map_err(e)?;
            c.take(4, "time").map_err(e)?;
            let crc = c.u32("crc").map_err(e)?;
            let compressed32 = c.u32("compressed size").map_err(e)?;
            let size32 = c.u32("size").map_err(e)?;
            let name_len = c.u16("name length").map_err(e)?;
            let extra_len = c.u16("extra length").map_err(e)?;
            let comment_len = c.u16("comment length").map_err(e)?;
            let disk = c.u16("disk").map_err(e)?;
            c.take(6, "attributes").map_err(e)?;
            let offset32 = c.u32("local header offset").map_err(e)?;
            let name = c.take(name_len.into(), "name").map_err(e)?;
            let extra = c.take(extra_len.into(), "extra field").map_err(e)?;
            c.take(comment_len.into(), "comment").map_err(e)?;
            let name =
                String::from_utf8(name.to_vec()).map_err(|_| e("the name is not UTF-8".into()))?;
            let e = |m: String| err(&source, format!("entry `{name}`: {m}"));
            if flags & 1 != 0 {
                return Err(e("encrypted entries are not supported".into()));
            }
            if disk != 0 {
                return Err(e("multi-disk archives are not supported".into()));
            }
            let (mut size, mut compressed, mut offset) = (
                u64::from(size32),
                u64::from(compressed32),
                u64::from(offset32),
            );
            apply_zip64(
                extra,
                [&mut size, &mut compressed, &mut offset],
                [size32, compressed32, offset32].map(|v| v == u32::MAX),
            )
            .map_err(e)?;
            entries.push((offset, name, method, crc, compressed, size));
        }
        // Local headers: each entry's data follows its own header; entries may not overlap.
        let mut resolved = Vec::with_capacity(entries.len());
        for (offset, name, method, crc, compressed, size) in entries {
            let e = |m: &str| err(&source, format!("entry `{name}`: {m}"));
            let header = usize::try_from(offset)
                .ok()
                .and_then(|o| bytes.get(o..)?.get(..LOCAL_HEADER_LEN as usize))
                .ok_or_else(|| e("its local header lies outside the file"))?;
            let mut c = Cursor::new(header);
            if c.u32("signature") != Ok(LOCAL_SIGNATURE) {
                return Err(e("bad local header signature"));
            }
            c.take(22, "local header").map_err(|m| e(&m))?;
            let name_len = c.u16("name length").map_err(|m| e(&m))?;
            let extra_len = c.u16("extra length").map_err(|m| e(&m))?;
            let data_start = offset + LOCAL_HEADER_LEN + u64::from(name_len) + u64::from(extra_len);
            let inside = data_start
                .checked_add(compressed)
                .is_some_and(|end| end <= bytes.len() as u64);
            if !inside {
                return Err(e("its data lies outside the file"));
            }
            resolved.push((
                offset,
                Entry {
                    name,
                    method,
                    crc,
                    compressed,
                    size,
                    data_start,
                },
            ));
        }
        resolved.sort_by_key(|(offset, _)| *offset);
        for pair in resolved.windows(2) {
            let (_, a) = &pair[0];
            let (b_offset, b) = &pair[1];
            if a.data_start + a.compressed > *b_offset {
                return Err(err(
                    &source,
                    format!("entries `{}` and `{}` overlap", a.name, b.name),
                ));
            }
        }
        let entries: Vec<Entry> = resolved.into_iter().map(|(_, e)| e).collect();
        let mut by_name = HashMap::with_capacity(entries.len());
        for (i, entry) in entries.iter().enumerate() {
            if by_name.insert(entry.name.clone(), i).is_some() {
                return Err(err(
                    &source,
                    format!("entry `{}` appears twice", entry.name),
                ));
            }
        }
        Ok(Archive {
            bytes,
            entries,
            by_name,
            source,
        })
    }

    /// The input named in errors.
    pub(crate) fn source(&self) -> &str {
        &self.source
    }

    /// Every entry, in the order of their data in the archive.
    pub(crate) fn entries(&self) -> &[Entry] {
        &self.entries
    }

    /// The entry named `name`.
    pub(crate) fn entry(&self, name: &str) -> Option<&Entry> {
        self.by_name.get(name).map(|&i| &self.entries[i])
    }

    /// The uncompressed bytes of `entry`, which may be at most `limit` bytes (the constant
    /// `limit_name`): borrowed when stored, inflated to exactly the claimed size when
    /// deflated; CRC-checked either way.
    pub(crate) fn read(
        &self,
        entry: &Entry,
        limit_name: &'static str,
        limit: u64,
    ) -> Result<Cow<'a, [u8]>> {
        let e = |m: &str| err(&self.source, format!("entry `{}`: {m}", entry.name));
        let input = format!("{} entry `{}`", self.source, entry.name);
        limits::check(limit_name, limit, "the entry's size", &input, entry.size)?;
        // In bounds: checked in `parse`.
        let raw =
            &self.bytes[entry.data_start as usize..(entry.data_start + entry.compressed) as usize];
        let data: Cow<'a, [u8]> = match entry.method {
            METHOD_STORED => {
                if entry.size != entry.compressed {
                    return Err(e("a stored entry whose sizes differ"));
                }
                Cow::Borrowed(raw)
            }
            METHOD_DEFLATE => {
                let ratio = entry.size.div_ceil(entry.compressed.max(1));
                limits::check(
                    "ZIP_MAX_DEFLATE_RATIO",
                    limits::ZIP_MAX_DEFLATE_RATIO,
                    "the claimed deflate ratio",
                    &input,
                    ratio,
                )?;
                // At most about 1 032 times the compressed bytes present (checked above).
                let mut out = Vec::with_capacity(entry.size as usize);
                flate2::read::DeflateDecoder::new(raw)
                    .take(entry.size + 1)
                    .read_to_end(&mut out)
                    .map_err(|x| e(&format!("bad deflate data: {x}")))?;
                if out.len() as u64 != entry.size {
                    return Err(e(&format!(
                        "inflates to {} bytes, the directory says {}",
                        if out.len() as u64 > entry.size {
                            "more".to_string()
                        } else {
                            out.len().to_string()
                        },
                        entry.size
                    )));
                }
                Cow::Owned(out)
            }
            other => {
                return Err(e(&format!(
                    "compression method {other} is not supported (only stored and deflate)"
                )));
            }
        };
        let mut crc = flate2::Crc::new();
        crc.update(&data);
        if crc.sum() != entry.crc {
            return Err(e(&format!(
                "CRC mismatch (stored {:08x}, computed {:08x}): the data is corrupt",
                entry.crc,
                crc.sum()
            )));
        }
        Ok(data)
    }
}
