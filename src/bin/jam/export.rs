//! `jam export-weights`: a reference checkpoint (or any weight file) → safetensors.

use candle_core::{DType, Device};
use std::path::PathBuf;

/// Arguments of `jam export-weights`.
#[derive(clap::Args)]
pub struct Args {
    /// The reference training checkpoint (`.pth`, tensors under `model_states`, or a plain
    /// state dict), or a safetensors file.
    pub input: PathBuf,
    /// The safetensors file to write.
    pub output: PathBuf,
    /// Float type of the written weights.
    #[arg(long, value_enum, default_value_t = WeightType::F32)]
    pub dtype: WeightType,
}

/// Float types a weight file can be written in.
#[derive(Clone, Copy, clap::ValueEnum)]
pub enum WeightType {
    F32,
    F16,
    Bf16,
}

impl From<WeightType> for DType {
    fn from(t: WeightType) -> DType {
        match t {
            WeightType::F32 => DType::F32,
            WeightType::F16 => DType::F16,
            WeightType::Bf16 => DType::BF16,
        }
    }
}

/// Loads, checks (the configuration must be a consistent JAM), writes.
pub fn run(args: Args) -> jam::Result<()> {
    // Either format, told by the file's first bytes.
    let predictor = jam::Predictor::load(&args.input, &Device::Cpu)?;
    let jam = predictor.model();
    jam.export_safetensors(&args.output, args.dtype.into())?;
    println!(
        "wrote {} ({} tensors, config {})",
        args.output.display(),
        jam.weights().tensors().len(),
        serde_json::to_string(jam.config())?
    );
    Ok(())
}
