//! safetensors weight files: the header checked against
//! [`limits::SAFETENSORS_MAX_HEADER_BYTES`] and against the data actually present before the
//! `safetensors` crate validates the layout; tensors built from the raw bytes for the types
//! this crate computes with or keeps as buffers, every other type refused by name.

use crate::error::{Error, Result};
use crate::formats::json;
use crate::limits;
use ::safetensors::{Dtype, SafeTensors};
use candle_core::{DType, Device, Tensor};
use std::collections::HashMap;

/// The candle dtype of a safetensors dtype, for the types read.
fn dtype(t: Dtype) -> Option<DType> {
    Some(match t {
        Dtype::F32 => DType::F32,
        Dtype::F16 => DType::F16,
        Dtype::BF16 => DType::BF16,
        Dtype::F64 => DType::F64,
        Dtype::I64 => DType::I64,
        Dtype::I32 => DType::I32,
        Dtype::I16 => DType::I16,
        Dtype::U32 => DType::U32,
        Dtype::U8 | Dtype::BOOL => DType::U8,
        _ => return None,
    })
}

/// Checks every tensor's end offset against the data present (the `safetensors` crate checks
/// the rest; this keeps its offset arithmetic far from overflow).
fn check_header(bytes: &[u8], source: &str) -> Result<()> {
    let bad = |m: String| Error::format(source, format!("not a readable safetensors file: {m}"));
    let len = bytes
        .get(..8)
        .map(|b| u64::from_le_bytes([b[0], b[1], b[2], b[3], b[4], b[5], b[6], b[7]]))
        .ok_or_else(|| bad("shorter than its 8-byte header length".into()))?;
    let present = bytes.len() as u64 - 8;
    if len > present {
        return Err(bad(format!(
            "it claims a {len}-byte header, only {present} bytes follow"
        )));
    }
    limits::check(
        "SAFETENSORS_MAX_HEADER_BYTES",
        limits::SAFETENSORS_MAX_HEADER_BYTES,
        "the safetensors header length",
        source,
        len,
    )?;
    let header = &bytes[8..8 + len as usize];
    let text = std::str::from_utf8(header).map_err(|_| bad("the header is not UTF-8".into()))?;
    let table: HashMap<String, serde_json::Value> = json::parse(
        text,
        source,
        "SAFETENSORS_MAX_HEADER_BYTES",
        limits::SAFETENSORS_MAX_HEADER_BYTES,
    )
    .map_err(|e| match e {
        Error::Json(e) => bad(format!("bad header: {e}")),
        other => other,
    })?;
    let data = (bytes.len() - 8 - header.len()) as u64;
    for (name, info) in &table {
        if name == "__metadata__" {
            continue;
        }
        let end = info
            .get("data_offsets")
            .and_then(|o| o.get(1))
            .and_then(serde_json::Value::as_u64);
        if let Some(end) = end
            && end > data
        {
            return Err(bad(format!(
                "tensor `{name}` ends at byte {end} of the data, which has {data}"
            )));
        }
    }
    Ok(())
}

/// Every tensor of the safetensors file `bytes` (named `source` in errors), sorted by name.
pub(crate) fn read(bytes: &[u8], source: &str) -> Result<Vec<(String, Tensor)>> {
    check_header(bytes, source)?;
    let st = SafeTensors::deserialize(bytes)
        .map_err(|e| Error::format(source, format!("not a readable safetensors file: {e}")))?;
    let mut out = Vec::new();
    for (name, view) in st.iter() {
        let dt = dtype(view.dtype()).ok_or_else(|| {
            Error::format(
                source,
                format!(
                    "tensor `{name}`: dtype {:?} is not supported (f32, f16, bf16, f64 weights; \
                     integer buffers)",
                    view.dtype()
                ),
            )
        })?;
        let t = Tensor::from_raw_buffer(view.data(), dt, view.shape(), &Device::Cpu)
            .map_err(|e| Error::format(source, format!("tensor `{name}`: {}", Error::from(e))))?;
        out.push((name.to_string(), t));
    }
    out.sort_by(|a, b| a.0.cmp(&b.0));
    Ok(out)
}
