//! CDR (XCDR1, "plain CDR"): the wire form of ROS 2 messages on DDS and in rosbag2.
//!
//! A payload is the 4-byte encapsulation header (`00 01` CDR_LE or `00 00` CDR_BE, then two
//! option bytes, written `00 00` and ignored on read), then the fields in declaration order:
//!
//! - each primitive aligned to its own size (`float64` to 8), the offset counted from the end
//!   of the header, the padding bytes zero when written and ignored when read;
//! - `bool` one byte, 0 or 1 (anything else is refused);
//! - `string`: a `uint32` length counting the terminating NUL, the UTF-8 bytes, the NUL;
//! - `T[]`: a `uint32` count, then the elements; `T[N]`: the `N` elements, no count;
//! - a nested message: its fields, in place (no alignment of its own beyond its first field's).
//!
//! The reader never panics and allocates only what the bytes present can fill: every read is
//! bounds-checked, a sequence count is checked against the bytes left (each element takes at
//! least [`Cdr::MIN_SIZE`] bytes) before its vector is allocated, and a vector reserves at most
//! as many bytes of memory as the payload has left.

use std::path::PathBuf;

use jam::{Error, Result};

/// Bytes of the encapsulation header.
const HEADER: usize = 4;

/// A value with a CDR wire form: a primitive, a string, an array, a sequence or a message.
pub(crate) trait Cdr: Sized {
    /// The fewest bytes a value takes on the wire, padding aside (at least 1). A sequence
    /// claiming more elements than the bytes left divided by this is refused before
    /// allocating.
    const MIN_SIZE: usize;

    /// Appends the value to `w`.
    fn write(&self, w: &mut Writer);

    /// Reads a value at `r`'s position.
    fn read(r: &mut Reader<'_>) -> Result<Self>;
}

/// Builds a little-endian CDR payload, header included.
pub(crate) struct Writer {
    buf: Vec<u8>,
}

impl Writer {
    /// A payload holding only the CDR_LE header `00 01 00 00`.
    pub(crate) fn new() -> Writer {
        let mut buf = Vec::with_capacity(256);
        buf.extend_from_slice(&[0, 1, 0, 0]);
        Writer { buf }
    }

    /// The payload.
    pub(crate) fn finish(self) -> Vec<u8> {
        self.buf
    }

    /// Zero padding up to a multiple of `n` bytes past the header.
    fn align(&mut self, n: usize) {
        let pad = (n - (self.buf.len() - HEADER) % n) % n;
        self.buf.resize(self.buf.len() + pad, 0);
    }

    /// A primitive of `N` bytes, aligned to `N`.
    fn primitive<const N: usize>(&mut self, le_bytes: [u8; N]) {
        self.align(N);
        self.buf.extend_from_slice(&le_bytes);
    }

    /// A `uint32` length or count.
    ///
    /// # Panics
    ///
    /// When `len` exceeds `u32::MAX`: CDR cannot state it (no message of this crate comes near).
    fn length(&mut self, len: usize) {
        let len = u32::try_from(len).unwrap_or_else(|_| {
            panic!("CDR: a sequence or string of {len} elements is longer than u32::MAX")
        });
        self.primitive(len.to_le_bytes());
    }
}

/// Reads a CDR payload (either byte order), naming the message and field on every error.
pub(crate) struct Reader<'a> {
    /// The whole payload, header included: offsets in errors count from its first byte.
    bytes: &'a [u8],
    pos: usize,
    little: bool,
    /// The root message's type name: the `path` of every error.
    root: &'static str,
    /// The field being read (`pkg/msg/Type.field`; empty in the header), for errors.
    field: &'static str,
}

/// The name of an encapsulation identifier (RTPS 2.5 §10, DDS-XTypes 1.3 §7.6.3.1.2).
fn encapsulation_name(id: u16) -> &'static str {
    match id {
        0x0000 => "CDR_BE",
        0x0001 => "CDR_LE",
        0x0002 => "PL_CDR_BE",
        0x0003 => "PL_CDR_LE",
        0x0006 => "CDR2_BE",
        0x0007 => "CDR2_LE",
        0x0008 => "D_CDR2_BE",
        0x0009 => "D_CDR2_LE",
        0x000a => "PL_CDR2_BE",
        0x000b => "PL_CDR2_LE",
        0x0010 => "XML",
        _ => "unknown",
    }
}

impl<'a> Reader<'a> {
    /// A reader of `bytes`, a payload of message `root`, past its encapsulation header.
    pub(crate) fn new(bytes: &'a [u8], root: &'static str) -> Result<Reader<'a>> {
        let mut r = Reader {
            bytes,
            pos: 0,
            little: true,
            root,
            field: "",
        };
        let header = r.take(HEADER, "encapsulation header")?;
        let id = u16::from_be_bytes([header[0], header[1]]);
        r.little = match id {
            0x0000 => false,
            0x0001 => true,
            _ => {
                return Err(r.error(
                    0,
                    format!(
                        "encapsulation {:02x} {:02x} ({}) is not read: only CDR_LE (00 01) and \
                         CDR_BE (00 00) are",
                        header[0],
                        header[1],
                        encapsulation_name(id)
                    ),
                ));
            }
        };
        Ok(r)
    }

    /// Names the field read next (`pkg/msg/Type.field`) in errors.
    pub(crate) fn at(&mut self, field: &'static str) {
        self.field = field;
    }

    /// A format error at byte `offset`.
    fn error(&self, offset: usize, message: String) -> Error {
        Error::Format {
            path: PathBuf::from(self.root),
            message: format!("byte offset {offset}: {message}"),
        }
    }

    /// Skips padding up to a multiple of `n` bytes past the header (possibly past the end: the
    /// next read then fails).
    fn align(&mut self, n: usize) {
        self.pos += (n - (self.pos - HEADER) % n) % n;
    }

    /// The next `n` bytes, or a truncation error about reading `kind`.
    fn take(&mut self, n: usize, kind: &str) -> Result<&'a [u8]> {
        let left = self.bytes.len().saturating_sub(self.pos);
        if left < n {
            let field = match self.field {
                "" => String::new(),
                f => format!(" `{f}`"),
            };
            return Err(self.error(
                self.pos,
                format!("truncated: {kind}{field} needs {n} bytes, {left} left"),
            ));
        }
        let out = &self.bytes[self.pos..self.pos + n];
        self.pos += n;
        Ok(out)
    }

    /// A primitive of `N` bytes, aligned to `N`, in little-endian byte order.
    fn primitive<const N: usize>(&mut self, kind: &str) -> Result<[u8; N]> {
        self.align(N);
        let mut out = [0u8; N];
        out.copy_from_slice(self.take(N, kind)?);
        if !self.little {
            out.reverse();
        }
        Ok(out)
    }

    /// A sequence's element count, refused when its elements (each at least `min_size` bytes)
    /// could not fit in the bytes left.
    fn count(&mut self, min_size: usize) -> Result<usize> {
        let n = u32::from_le_bytes(self.primitive("sequence count")?);
        let left = self.bytes.len().saturating_sub(self.pos);
        let need = u64::from(n).saturating_mul(min_size.max(1) as u64);
        if need > left as u64 {
            return Err(self.error(
                self.pos - 4,
                format!(
                    "sequence `{}`: count {n} needs at least {need} bytes, {left} left",
                    self.field
                ),
            ));
        }
        Ok(n as usize)
    }
}

macro_rules! number {
    ($($ty:ty => $kind:literal),* $(,)?) => {$(
        impl Cdr for $ty {
            const MIN_SIZE: usize = size_of::<$ty>();

            fn write(&self, w: &mut Writer) {
                w.primitive(self.to_le_bytes());
            }

            fn read(r: &mut Reader<'_>) -> Result<Self> {
                Ok(<$ty>::from_le_bytes(r.primitive($kind)?))
            }
        }
    )*};
}

number!(
    u8 => "uint8",
    i32 => "int32",
    u32 => "uint32",
    f32 => "float32",
    f64 => "float64",
);

impl Cdr for bool {
    const MIN_SIZE: usize = 1;

    fn write(&self, w: &mut Writer) {
        w.primitive([u8::from(*self)]);
    }

    fn read(r: &mut Reader<'_>) -> Result<Self> {
        let [b] = r.primitive("bool")?;
        match b {
            0 => Ok(false),
            1 => Ok(true),
            _ => Err(r.error(r.pos - 1, format!("bool `{}` is {b}, not 0 or 1", r.field))),
        }
    }
}

impl Cdr for String {
    /// The length and the NUL.
    const MIN_SIZE: usize = 5;

    fn write(&self, w: &mut Writer) {
        w.length(self.len() + 1);
        w.buf.extend_from_slice(self.as_bytes());
        w.buf.push(0);
    }

    fn read(r: &mut Reader<'_>) -> Result<Self> {
        let start = r.pos;
        let len = u32::from_le_bytes(r.primitive("string length")?) as usize;
        let Some(text_len) = len.checked_sub(1) else {
            return Err(r.error(
                start,
                format!("string `{}`: length 0 leaves no room for its NUL", r.field),
            ));
        };
        let bytes = r.take(len, "string")?;
        if bytes[text_len] != 0 {
            return Err(r.error(
                r.pos - 1,
                format!(
                    "string `{}` of length {len} does not end in NUL (its last byte is 0x{:02x})",
                    r.field, bytes[text_len]
                ),
            ));
        }
        match std::str::from_utf8(&bytes[..text_len]) {
            Ok(s) => Ok(s.to_owned()),
            Err(e) => Err(r.error(
                r.pos - len,
                format!("string `{}` is not UTF-8: {e}", r.field),
            )),
        }
    }
}

impl<T: Cdr + Copy + Default, const N: usize> Cdr for [T; N] {
    const MIN_SIZE: usize = N * T::MIN_SIZE;

    fn write(&self, w: &mut Writer) {
        for x in self {
            x.write(w);
        }
    }

    fn read(r: &mut Reader<'_>) -> Result<Self> {
        let mut out = [T::default(); N];
        for x in &mut out {
            *x = T::read(r)?;
        }
        Ok(out)
    }
}

impl<T: Cdr> Cdr for Vec<T> {
    /// The count.
    const MIN_SIZE: usize = 4;

    fn write(&self, w: &mut Writer) {
        w.length(self.len());
        for x in self {
            x.write(w);
        }
    }

    fn read(r: &mut Reader<'_>) -> Result<Self> {
        let field = r.field;
        let n = r.count(T::MIN_SIZE)?;
        // Reserve no more memory than the bytes left (a value may take more memory than wire
        // bytes): nested sequences then hold at most a few times the payload, whatever it says.
        let left = r.bytes.len().saturating_sub(r.pos);
        let mut out = Vec::with_capacity(n.min(left / size_of::<T>().max(1)));
        for _ in 0..n {
            // Each element's fields name themselves; a primitive element keeps the sequence's.
            r.at(field);
            out.push(T::read(r)?);
        }
        Ok(out)
    }
}
