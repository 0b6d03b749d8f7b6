//! Loading, freeing and describing a predictor.

use crate::ffi::{Out, arg, free_handle, into_handle, path, slice};
use crate::status::{Failure, JamStatus, boundary};
use candle_core::Device;
use std::ffi::{c_char, c_void};
use std::sync::Arc;

use jam_core::scene::STEP_SECONDS;

/// A loaded JAM model (opaque). Immutable once loaded: any number of threads may predict with
/// the same `const JamPredictor *` at the same time. Free it with `jam_predictor_free`, after
/// every call that uses it has returned. Sessions made from it hold their own reference to
/// the model, so it may be freed before them.
pub struct JamPredictor {
    pub(crate) inner: Arc<jam_core::Predictor>,
}

/// A predictor's configuration, read from its weights.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JamModelConfig {
    /// K: scene-level joint modes per prediction (paper: 6).
    pub joint_modes: usize,
    /// M: stage-1 marginal proposals per agent (paper: 64).
    pub marginal_modes: usize,
    /// T: predicted steps per trajectory (paper: 80).
    pub future_steps: usize,
    /// Seconds between two predicted steps, and between two history steps (0.1).
    pub step_seconds: f64,
    /// History steps the model reads up to and including the current step (11).
    pub history_steps: usize,
    /// Layers of the encoder's scene transformer (paper: 6).
    pub encoder_layers: usize,
}

/// Loads a predictor from a weights file, its format told by its first bytes whatever its
/// name: a reference PyTorch training checkpoint (a zip; tensors under `model_states`,
/// `module.` prefixes) or safetensors with the reference's key names (f32, f16 or bf16; the
/// model computes in f32).
///
/// On success `*out` receives a new predictor, owned by the caller (free it with
/// `jam_predictor_free`). Errors: `JAM_ERROR_NULL_ARGUMENT` (`path` or `out`),
/// `JAM_ERROR_IO` (the file cannot be read), `JAM_ERROR_FORMAT` (it is not safetensors or a
/// checkpoint), `JAM_ERROR_LIMIT` (over the weight file size limit), `JAM_ERROR_WEIGHTS`
/// (missing or misshapen weights).
///
/// # Safety
/// `path` is NULL or a NUL-terminated string (bytes of a file name); `out` is NULL or points
/// to writable memory for a pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn jam_predictor_load(
    path: *const c_char,
    out: *mut *mut JamPredictor,
) -> JamStatus {
    boundary(|| {
        // SAFETY: the caller's contract for `path`.
        let path = unsafe { self::path(path, "path") }?;
        let out = Out::new(out, "out")?;
        let inner = jam_core::Predictor::load(&path, &Device::Cpu).map_err(Failure::weights)?;
        // SAFETY: `out` points to writable memory for a pointer (the caller's contract).
        unsafe {
            out.write(into_handle(JamPredictor {
                inner: Arc::new(inner),
            }))
        };
        Ok(())
    })
}

/// `jam_predictor_load_precision`: the dense layers in float32 (exact, the default of
/// `jam_predictor_load`).
pub const JAM_PRECISION_F32: i32 = 0;
/// `jam_predictor_load_precision`: the dense layers in int8 (AVX-512 VNNI): faster, less exact.
pub const JAM_PRECISION_INT8: i32 = 1;
/// `jam_predictor_load_precision`: the dense layers in bfloat16 (AVX-512 BF16): faster, less
/// exact.
pub const JAM_PRECISION_BF16: i32 = 2;

/// `jam_predictor_load` with the dense layers' arithmetic chosen: `JAM_PRECISION_F32`,
/// `JAM_PRECISION_INT8` or `JAM_PRECISION_BF16`. Layers too narrow to gain and the Gaussian
/// heads stay f32; on a CPU without the instructions every layer does.
///
/// Errors: those of `jam_predictor_load`, and `JAM_ERROR_INVALID_INPUT` for a precision that
/// is none of the three.
///
/// # Safety
/// As `jam_predictor_load`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn jam_predictor_load_precision(
    path: *const c_char,
    precision: i32,
    out: *mut *mut JamPredictor,
) -> JamStatus {
    boundary(|| {
        // SAFETY: the caller's contract for `path`.
        let path = unsafe { self::path(path, "path") }?;
        let out = Out::new(out, "out")?;
        let precision = match precision {
            JAM_PRECISION_F32 => jam_core::Precision::F32,
            JAM_PRECISION_INT8 => jam_core::Precision::Int8,
            JAM_PRECISION_BF16 => jam_core::Precision::Bf16,
            other => {
                return Err(Failure::from_error(jam_core::Error::Invalid(format!(
                    "precision {other}: not JAM_PRECISION_F32 (0), _INT8 (1) or _BF16 (2)"
                ))));
            }
        };
        let options = jam_core::PredictorOptions {
            precision,
            ..jam_core::PredictorOptions::default()
        };
        let inner = jam_core::Predictor::load(&path, options).map_err(Failure::weights)?;
        // SAFETY: `out` points to writable memory for a pointer (the caller's contract).
        unsafe {
            out.write(into_handle(JamPredictor {
                inner: Arc::new(inner),
            }))
        };
        Ok(())
    })
}

/// Loads a predictor from the bytes of a weights file in memory: a reference PyTorch training
/// checkpoint (a zip archive, as `torch.save` writes) or safetensors (reference key names; f32,
/// f16 or bf16), told apart by the bytes. The bytes are copied: the buffer may be freed when
/// the call returns.
///
/// On success `*out` receives a new predictor, owned by the caller. Errors:
/// `JAM_ERROR_NULL_ARGUMENT` (`data` with `len` > 0, or `out`), `JAM_ERROR_FORMAT`,
/// `JAM_ERROR_LIMIT`, `JAM_ERROR_WEIGHTS` (as `jam_predictor_load`).
///
/// # Safety
/// `data` is NULL or points to `len` readable bytes; `out` is NULL or points to writable
/// memory for a pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn jam_predictor_load_buffer(
    data: *const c_void,
    len: usize,
    out: *mut *mut JamPredictor,
) -> JamStatus {
    boundary(|| {
        // SAFETY: the caller's contract for `data` and `len`.
        let bytes = unsafe { slice(data.cast::<u8>(), len, "data") }?;
        let out = Out::new(out, "out")?;
        // The library tells the format by the first bytes.
        let inner = jam_core::Predictor::load(bytes, &Device::Cpu).map_err(Failure::weights)?;
        // SAFETY: `out` points to writable memory for a pointer (the caller's contract).
        unsafe {
            out.write(into_handle(JamPredictor {
                inner: Arc::new(inner),
            }))
        };
        Ok(())
    })
}

/// Frees a predictor and sets `*predictor` to NULL. `predictor` NULL or `*predictor` NULL is a
/// no-op (`JAM_OK`). No call may be using the predictor, on any thread.
///
/// # Safety
/// `predictor` is NULL or points to a pointer that is NULL or came from `jam_predictor_load*`
/// and has not been freed.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn jam_predictor_free(predictor: *mut *mut JamPredictor) -> JamStatus {
    // SAFETY: the caller's contract for `predictor`.
    boundary(|| unsafe { free_handle(predictor, "predictor") })
}

/// Writes the predictor's configuration to `*out`. Errors: `JAM_ERROR_NULL_ARGUMENT`.
///
/// # Safety
/// `predictor` is NULL or a live predictor; `out` is NULL or points to a writable
/// `JamModelConfig`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn jam_predictor_config(
    predictor: *const JamPredictor,
    out: *mut JamModelConfig,
) -> JamStatus {
    boundary(|| {
        // SAFETY: the caller's contract for `predictor`.
        let predictor = unsafe { arg(predictor, "predictor") }?;
        let out = Out::new(out, "out")?;
        let c = predictor.inner.config();
        let config = JamModelConfig {
            joint_modes: c.joint_modes,
            marginal_modes: c.marginal_modes,
            future_steps: c.future_len,
            step_seconds: STEP_SECONDS,
            history_steps: jam_core::scene::HISTORY,
            encoder_layers: c.encoder_layers,
        };
        // SAFETY: `out` points to a writable `JamModelConfig` (the caller's contract).
        unsafe { out.write(config) };
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    #[test]
    fn step_seconds_is_the_cores() {
        assert_eq!(super::STEP_SECONDS as f32, jam_core::modes::STEP_SECONDS);
    }
}
