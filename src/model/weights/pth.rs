//! PyTorch checkpoints (`torch.save`'s zip format, PyTorch ≥ 1.6): `<prefix>/data.pkl` (the
//! pickled object, read by [`super::pickle`]) and one entry `<prefix>/data/<key>` per
//! storage.
//!
//! The state dict is the dict under `model_states` (the reference training script's
//! checkpoint) when the top-level dict has that key, else the top-level dict itself; its
//! tensor values are the weights, other values (epoch counters, …) are ignored. Every claim is
//! checked before anything is allocated: a storage entry must exist and hold exactly the
//! bytes its pickle claims, and a tensor must lie inside its storage and may not have more
//! elements than it.

use super::pickle::{Id, Pickle, Storage, StorageType, TensorRef, Value};
use crate::error::{Error, Result};
use crate::formats::zip::Archive;
use crate::limits;
use candle_core::{DType, Device, Tensor};
use std::borrow::Cow;
use std::collections::HashMap;

/// The key under which the reference training script saves the state dict.
const STATE_KEY: &str = "model_states";

fn err(source: &str, msg: impl std::fmt::Display) -> Error {
    Error::format(source, msg)
}

/// The candle dtype of a storage type, and the bytes of an element of it.
fn dtype(t: StorageType) -> DType {
    match t {
        StorageType::Float => DType::F32,
        StorageType::Double => DType::F64,
        StorageType::Half => DType::F16,
        StorageType::BFloat16 => DType::BF16,
        StorageType::Long => DType::I64,
        StorageType::Int => DType::I32,
        StorageType::Short => DType::I16,
        // Bools are bytes 0 / 1.
        StorageType::Byte | StorageType::Bool => DType::U8,
    }
}

/// The one `<prefix>/data.pkl` entry's prefix.
fn prefix(archive: &Archive<'_>) -> Result<String> {
    let mut found = archive.entries().iter().filter_map(|e| {
        let (prefix, file) = e.name.split_once('/')?;
        (file == "data.pkl").then(|| prefix.to_string())
    });
    let first = found.next().ok_or_else(|| {
        err(
            archive.source(),
            "not a PyTorch checkpoint: no `<name>/data.pkl` entry in the archive",
        )
    })?;
    if let Some(second) = found.next() {
        return Err(err(
            archive.source(),
            format!("two pickles in one checkpoint: `{first}/data.pkl` and `{second}/data.pkl`"),
        ));
    }
    Ok(first)
}

/// The state dict's `(name, tensor)` pairs, in pickle order.
fn state_dict<'p>(pickle: &'p Pickle, source: &str) -> Result<Vec<(&'p str, &'p TensorRef)>> {
    let dict = |id: Id, what: &str| -> Result<&'p [(Id, Id)]> {
        match pickle.get(id) {
            Value::Dict(items) => Ok(items),
            other => Err(err(
                source,
                format!("{what} is {}, expected a dict", other.kind()),
            )),
        }
    };
    let key = |id: Id| match pickle.get(id) {
        Value::Str(s) => Some(s.as_str()),
        _ => None,
    };
    let root = dict(pickle.root(), "the checkpoint")?;
    let state = match root.iter().find(|(k, _)| key(*k) == Some(STATE_KEY)) {
        Some(&(_, v)) => dict(v, "`model_states`")?,
        None => root,
    };
    let mut seen = std::collections::HashSet::new();
    let mut out = Vec::new();
    for &(k, v) in state {
        let Value::Tensor(t) = pickle.get(v) else {
            continue;
        };
        let name =
            key(k).ok_or_else(|| err(source, "a state-dict tensor whose key is not a string"))?;
        if !seen.insert(name) {
            return Err(err(source, format!("tensor `{name}` appears twice")));
        }
        out.push((name, t));
    }
    Ok(out)
}

/// The bytes of a tensor: its strided view of `storage` gathered in row-major order.
fn gather(name: &str, t: &TensorRef, storage: &[u8], source: &str) -> Result<Vec<u8>> {
    let size = t.storage.dtype.size() as usize;
    let bad = |m: String| err(source, format!("tensor `{name}`: {m}"));
    let numel = t
        .shape
        .iter()
        .try_fold(1u64, |n, &d| n.checked_mul(d))
        .filter(|&n| n <= t.storage.numel)
        .ok_or_else(|| {
            bad(format!(
                "size {:?} has more elements than its storage `{}` ({})",
                t.shape, t.storage.key, t.storage.numel
            ))
        })?;
    if numel == 0 {
        return Ok(Vec::new());
    }
    // The last element's index: every index of the view is at most this.
    t.shape
        .iter()
        .zip(&t.stride)
        .try_fold(t.offset, |acc, (&d, &s)| {
            acc.checked_add((d - 1).checked_mul(s)?)
        })
        .filter(|&i| i < t.storage.numel)
        .ok_or_else(|| {
            bad(format!(
                "offset {} with size {:?} and stride {:?} reaches past its storage `{}` ({} \
                 elements)",
                t.offset, t.shape, t.stride, t.storage.key, t.storage.numel
            ))
        })?;
    // All in range of `storage` (checked above, and the storage holds numel · size bytes).
    let numel = numel as usize;
    let shape: Vec<usize> = t.shape.iter().map(|&d| d as usize).collect();
    let stride: Vec<usize> = t.stride.iter().map(|&s| s as usize).collect();
    let offset = t.offset as usize;
    let mut contiguous = Vec::with_capacity(shape.len());
    let mut step = 1usize;
    for &d in shape.iter().rev() {
        contiguous.push(step);
        step *= d;
    }
    contiguous.reverse();
    let is_contiguous = shape
        .iter()
        .zip(stride.iter().zip(&contiguous))
        .all(|(&d, (&s, &c))| d == 1 || s == c);
    if is_contiguous {
        return Ok(storage[offset * size..(offset + numel) * size].to_vec());
    }
    let mut out = Vec::with_capacity(numel * size);
    let mut index = vec![0usize; shape.len()];
    for _ in 0..numel {
        let at = offset + index.iter().zip(&stride).map(|(i, s)| i * s).sum::<usize>();
        out.extend_from_slice(&storage[at * size..(at + 1) * size]);
        for (i, &d) in index.iter_mut().zip(&shape).rev() {
            *i += 1;
            if *i < d {
                break;
            }
            *i = 0;
        }
    }
    Ok(out)
}

/// Every tensor of the checkpoint archive `bytes` (named `source` in errors), sorted by name.
pub(crate) fn read(bytes: &[u8], source: &str) -> Result<Vec<(String, Tensor)>> {
    let archive = Archive::parse(bytes, source)?;
    let prefix = prefix(&archive)?;
    if let Some(entry) = archive.entry(&format!("{prefix}/byteorder")) {
        let order = archive.read(entry, "PTH_MAX_PICKLE_BYTES", limits::PTH_MAX_PICKLE_BYTES)?;
        if &order[..] != b"little" {
            return Err(err(
                source,
                format!(
                    "byte order `{}` is not supported (only little-endian checkpoints)",
                    String::from_utf8_lossy(&order)
                ),
            ));
        }
    }
    let pkl = archive
        .entry(&format!("{prefix}/data.pkl"))
        .ok_or_else(|| err(source, "no data.pkl"))?;
    let pkl = archive.read(pkl, "PTH_MAX_PICKLE_BYTES", limits::PTH_MAX_PICKLE_BYTES)?;
    let pickle = Pickle::parse(&pkl, &format!("{source} data.pkl")).map_err(|e| match e {
        Error::Invalid(m) => err(source, m),
        other => other,
    })?;
    let tensors = state_dict(&pickle, source)?;
    if tensors.is_empty() {
        return Err(err(
            source,
            format!(
                "the checkpoint holds no tensors (neither under `{STATE_KEY}` nor at the top \
                 level)"
            ),
        ));
    }
    let mut storages: HashMap<&str, (&Storage, Cow<'_, [u8]>)> = HashMap::new();
    let mut out = Vec::with_capacity(tensors.len());
    for (name, t) in tensors {
        let key = t.storage.key.as_str();
        if !storages.contains_key(key) {
            let entry_name = format!("{prefix}/data/{key}");
            let entry = archive.entry(&entry_name).ok_or_else(|| {
                err(
                    source,
                    format!(
                        "tensor `{name}`: its storage `{key}` (entry `{entry_name}`) is missing \
                         from the archive"
                    ),
                )
            })?;
            let expected = t.storage.numel.checked_mul(t.storage.dtype.size());
            if expected != Some(entry.size) {
                return Err(err(
                    source,
                    format!(
                        "tensor `{name}`: storage `{key}` claims {} elements of {:?}, its entry \
                         holds {} bytes",
                        t.storage.numel, t.storage.dtype, entry.size
                    ),
                ));
            }
            let data = archive.read(
                entry,
                "WEIGHTS_MAX_FILE_BYTES",
                limits::WEIGHTS_MAX_FILE_BYTES,
            )?;
            storages.insert(key, (&t.storage, data));
        }
        let (storage, data) = &storages[key];
        if *storage != &t.storage {
            return Err(err(
                source,
                format!(
                    "tensor `{name}`: storage `{key}` is claimed as {:?} × {} here and as {:?} × \
                     {} elsewhere",
                    t.storage.dtype, t.storage.numel, storage.dtype, storage.numel
                ),
            ));
        }
        let bytes = gather(name, t, data, source)?;
        let shape: Vec<usize> = t.shape.iter().map(|&d| d as usize).collect();
        let tensor = Tensor::from_raw_buffer(&bytes, dtype(t.storage.dtype), &shape, &Device::Cpu)
            .map_err(|e| err(source, format!("tensor `{name}`: {}", Error::from(e))))?;
        out.push((name.to_string(), tensor));
    }
    out.sort_by(|a, b| a.0.cmp(&b.0));
    Ok(out)
}
