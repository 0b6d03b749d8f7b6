//! numpy's `.npy` arrays and `.npz` archives of them (`np.savez` stored, `np.savez_compressed`
//! deflated), read without trusting what the header claims: the shape must need exactly the
//! bytes the array holds, before anything is allocated.
//!
//! Little-endian (or byte-sized) bool, integer and float arrays in C order are read;
//! big-endian, Fortran-ordered, structured and object arrays are refused with a message.

use super::Cursor;
use super::zip::Archive;
use crate::error::{Error, Result};
use crate::limits;
use std::borrow::Cow;

const MAGIC: &[u8] = b"\x93NUMPY";

/// The element type of an array.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Dtype {
    Bool,
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    I64,
    U64,
    F16,
    F32,
    F64,
}

impl Dtype {
    fn parse(descr: &str) -> std::result::Result<Dtype, String> {
        let mut chars = descr.chars();
        let order = chars.next();
        let code = chars.as_str();
        let dtype = match code {
            "b1" => Dtype::Bool,
            "i1" => Dtype::I8,
            "u1" => Dtype::U8,
            "i2" => Dtype::I16,
            "u2" => Dtype::U16,
            "i4" => Dtype::I32,
            "u4" => Dtype::U32,
            "i8" => Dtype::I64,
            "u8" => Dtype::U64,
            "f2" => Dtype::F16,
            "f4" => Dtype::F32,
            "f8" => Dtype::F64,
            _ => return Err(format!("dtype `{descr}` is not supported")),
        };
        match order {
            Some('<') => Ok(dtype),
            Some('|' | '>' | '=') if dtype.size() == 1 => Ok(dtype),
            Some('>') => Err(format!("big-endian dtype `{descr}` is not supported")),
            _ => Err(format!("dtype `{descr}` is not supported")),
        }
    }

    /// Bytes per element.
    pub(crate) fn size(self) -> usize {
        match self {
            Dtype::Bool | Dtype::I8 | Dtype::U8 => 1,
            Dtype::I16 | Dtype::U16 | Dtype::F16 => 2,
            Dtype::I32 | Dtype::U32 | Dtype::F32 => 4,
            Dtype::I64 | Dtype::U64 | Dtype::F64 => 8,
        }
    }

    /// numpy's name, e.g. `float32 (<f4)`.
    pub(crate) fn name(self) -> &'static str {
        match self {
            Dtype::Bool => "bool (|b1)",
            Dtype::I8 => "int8 (|i1)",
            Dtype::U8 => "uint8 (|u1)",
            Dtype::I16 => "int16 (<i2)",
            Dtype::U16 => "uint16 (<u2)",
            Dtype::I32 => "int32 (<i4)",
            Dtype::U32 => "uint32 (<u4)",
            Dtype::I64 => "int64 (<i8)",
            Dtype::U64 => "uint64 (<u8)",
            Dtype::F16 => "float16 (<f2)",
            Dtype::F32 => "float32 (<f4)",
            Dtype::F64 => "float64 (<f8)",
        }
    }
}

/// One array: its type, shape and exactly `product(shape) × size` bytes of data.
pub(crate) struct Array<'a> {
    pub dtype: Dtype,
    pub shape: Vec<usize>,
    data: Cow<'a, [u8]>,
}

/// The header: `{'descr': '<f4', 'fortran_order': False, 'shape': (2, 11, 9), }`.
struct Header {
    descr: String,
    fortran_order: bool,
    shape: Vec<u64>,
}

/// A parser for the Python literal numpy writes as the header (a dict of a string, a bool
/// and a tuple of integers) — nothing more general.
struct Literal<'a> {
    text: &'a [u8],
    pos: usize,
    /// Dimensions seen in the shape (only the first [`limits::NPY_MAX_DIMS`] are kept).
    dims_seen: u64,
}

impl Literal<'_> {
    fn skip_space(&mut self) {
        while self.text.get(self.pos).is_some_and(u8::is_ascii_whitespace) {
            self.pos += 1;
        }
    }

    fn peek(&mut self) -> Option<u8> {
        self.skip_space();
        self.text.get(self.pos).copied()
    }

    fn expect(&mut self, c: u8) -> std::result::Result<(), String> {
        if self.peek() == Some(c) {
            self.pos += 1;
            Ok(())
        } else {
            Err(format!("expected `{}` at byte {}", c as char, self.pos))
        }
    }

    fn string(&mut self) -> std::result::Result<String, String> {
        let quote = match self.peek() {
            Some(q @ (b'\'' | b'"')) => q,
            _ => return Err(format!("expected a string at byte {}", self.pos)),
        };
        self.pos += 1;
        let start = self.pos;
        while let Some(&c) = self.text.get(self.pos) {
            self.pos += 1;
            if c == quote {
                return String::from_utf8(self.text[start..self.pos - 1].to_vec())
                    .map_err(|_| "a string that is not UTF-8".to_string());
            }
            if c == b'\\' {
                return Err("escapes in header strings are not supported".into());
            }
        }
        Err("an unterminated string".into())
    }

    fn word(&mut self) -> &[u8] {
        self.skip_space();
        let start = self.pos;
        while self
            .text
            .get(self.pos)
            .is_some_and(|c| c.is_ascii_alphanumeric() || *c == b'_')
        {
            self.pos += 1;
        }
        &self.text[start..self.pos]
    }

    fn shape(&mut self) -> std::result::Result<Vec<u64>, String> {
        self.expect(b'(')?;
        let mut dims = Vec::new();
        loop {
            if self.peek() == Some(b')') {
                self.pos += 1;
                return Ok(dims);
            }
            let word = self.word();
            let dim = std::str::from_utf8(word)
                .ok()
                .filter(|w| !w.is_empty() && w.bytes().all(|b| b.is_ascii_digit()))
                .and_then(|w| w.parse::<u64>().ok())
                .ok_or_else(|| format!("a bad dimension at byte {}", self.pos))?;
            self.dims_seen += 1;
            if self.dims_seen <= limits::NPY_MAX_DIMS {
                dims.push(dim);
            }
            match self.peek() {
                Some(b',') => self.pos += 1,
                Some(b')') => {}
                _ => return Err(format!("expected `,` or `)` at byte {}", self.pos)),
            }
        }
    }

    fn header(&mut self) -> std::result::Result<Header, String> {
        let (mut descr, mut fortran_order, mut shape) = (None, None, None);
        self.expect(b'{')?;
        loop {
            if self.peek() == Some(b'}') {
                self.pos += 1;
                break;
            }
            let key = self.string()?;
            self.expect(b':')?;
            let duplicate = match key.as_str() {
                "descr" => descr.replace(self.string()?).is_some(),
                "fortran_order" => {
                    let value = match self.word() {
                        b"True" => true,
                        b"False" => false,
                        _ => return Err("fortran_order is neither True nor False".into()),
                    };
                    fortran_order.replace(value).is_some()
                }
                "shape" => shape.replace(self.shape()?).is_some(),
                other => return Err(format!("unexpected key `{other}`")),
            };
            if duplicate {
                return Err(format!("key `{key}` appears twice"));
            }
            match self.peek() {
                Some(b',') => self.pos += 1,
                Some(b'}') => {}
                _ => return Err(format!("expected `,` or `}}` at byte {}", self.pos)),
            }
        }
        if self.peek().is_some() {
            return Err(format!("trailing text at byte {}", self.pos));
        }
        Ok(Header {
            descr: descr.ok_or("no descr")?,
            fortran_order: fortran_order.ok_or("no fortran_order")?,
            shape: shape.ok_or("no shape")?,
        })
    }
}

impl<'a> Array<'a> {
    /// Parses one `.npy` file, the array `name` of the file `source` (named in errors).
    pub(crate) fn parse(bytes: Cow<'a, [u8]>, source: &str, name: &str) -> Result<Array<'a>> {
        let e = |m: String| Error::format(source, format!("array `{name}`: {m}"));
        let what = format!("{source} array `{name}`");
        let (header, data_start) = {
            let mut c = Cursor::new(&bytes);
            let magic = c.take(MAGIC.len() as u64, "magic").map_err(e)?;
            if magic != MAGIC {
                return Err(e("not an .npy array (bad magic)".into()));
            }
            let major = c.u8("version").map_err(e)?;
            let _minor = c.u8("version").map_err(e)?;
            let header_len = match major {
                1 => u64::from(c.u16("header length").map_err(e)?),
                2 | 3 => u64::from(c.u32("header length").map_err(e)?),
                v => return Err(e(format!("format version {v} is not supported"))),
            };
            limits::check(
                "NPY_MAX_HEADER_BYTES",
                limits::NPY_MAX_HEADER_BYTES,
                "the header length",
                &what,
                header_len,
            )?;
            let text = c.take(header_len, "header").map_err(e)?;
            let mut literal = Literal {
                text,
                pos: 0,
                dims_seen: 0,
            };
            let header = literal
                .header()
                .map_err(|m| e(format!("bad header: {m}")))?;
            limits::check(
                "NPY_MAX_DIMS",
                limits::NPY_MAX_DIMS,
                "the number of dimensions",
                &what,
                literal.dims_seen,
            )?;
            (header, c.pos())
        };
        let dtype = Dtype::parse(&header.descr).map_err(e)?;
        if header.fortran_order {
            return Err(e("Fortran-ordered arrays are not supported".into()));
        }
        let held = bytes.len() - data_start;
        let needed = header
            .shape
            .iter()
            .try_fold(dtype.size() as u64, |n, &d| n.checked_mul(d));
        if needed != Some(held as u64) {
            return Err(e(format!(
                "shape {:?} of {} needs {} bytes, the array holds {held}",
                header.shape,
                dtype.name(),
                needed.map_or("more than 2^64".to_string(), |n| n.to_string()),
            )));
        }
        // Every dimension is at most the byte count (or the product is 0), so fits usize.
        let shape = header.shape.iter().map(|&d| d as usize).collect();
        let data = match bytes {
            Cow::Borrowed(b) => Cow::Borrowed(&b[data_start..]),
            Cow::Owned(mut v) => {
                v.drain(..data_start);
                Cow::Owned(v)
            }
        };
        Ok(Array { dtype, shape, data })
    }

    /// The values of a float32 array; `None` for any other type.
    pub(crate) fn f32s(&self) -> Option<Vec<f32>> {
        (self.dtype == Dtype::F32).then(|| {
            self.data
                .chunks_exact(4)
                .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
                .collect()
        })
    }

    /// The values of a float32 or float64 array as f64 (exact); `None` for any other type.
    pub(crate) fn f64s(&self) -> Option<Vec<f64>> {
        match self.dtype {
            Dtype::F32 => self.f32s().map(|v| v.into_iter().map(f64::from).collect()),
            Dtype::F64 => Some(
                self.data
                    .chunks_exact(8)
                    .map(|b| f64::from_le_bytes(b.try_into().unwrap_or([0; 8])))
                    .collect(),
            ),
            _ => None,
        }
    }

    /// The values of an integer array as i64; `None` for a float or bool array or a uint64
    /// value above `i64::MAX` (nothing is rounded or wrapped).
    pub(crate) fn i64s(&self) -> Option<Vec<i64>> {
        let d = &self.data;
        let n = self.dtype.size();
        let le = |b: &[u8]| -> u64 {
            let mut buf = [0u8; 8];
            buf[..b.len()].copy_from_slice(b);
            u64::from_le_bytes(buf)
        };
        let signed = |b: &[u8]| -> i64 {
            let shift = 64 - 8 * b.len() as u32;
            ((le(b) << shift) as i64) >> shift
        };
        match self.dtype {
            Dtype::I8 | Dtype::I16 | Dtype::I32 | Dtype::I64 => {
                Some(d.chunks_exact(n).map(signed).collect())
            }
            Dtype::U8 | Dtype::U16 | Dtype::U32 | Dtype::U64 => d
                .chunks_exact(n)
                .map(|b| i64::try_from(le(b)).ok())
                .collect(),
            _ => None,
        }
    }
}

/// An npz archive: `<name>.npy` entries.
pub(crate) struct Npz<'a> {
    archive: Archive<'a>,
}

impl<'a> Npz<'a> {
    /// Parses the archive `bytes`; `source` names it in errors.
    pub(crate) fn parse(bytes: &'a [u8], source: impl std::fmt::Display) -> Result<Self> {
        Ok(Npz {
            archive: Archive::parse(bytes, source)?,
        })
    }

    /// The input named in errors.
    pub(crate) fn source(&self) -> &str {
        self.archive.source()
    }

    /// Whether the archive holds array `name`.
    pub(crate) fn contains(&self, name: &str) -> bool {
        self.archive.entry(&format!("{name}.npy")).is_some()
    }

    /// Array `name` (entry `name.npy`), `None` when absent.
    pub(crate) fn array(&self, name: &str) -> Result<Option<Array<'a>>> {
        let Some(entry) = self.archive.entry(&format!("{name}.npy")) else {
            return Ok(None);
        };
        let bytes = self
            .archive
            .read(entry, "NPZ_MAX_ARRAY_BYTES", limits::NPZ_MAX_ARRAY_BYTES)?;
        Array::parse(bytes, self.source(), name).map(Some)
    }
}
