//! The building blocks the reference takes from `torch.nn`: Linear, Sequential MLPs,
//! Embedding, LayerNorm, a two-layer LSTM, MultiheadAttention, and the reference's
//! `SelfTransformer` / `CrossTransformer` / `nn.TransformerEncoderLayer` blocks.

pub use super::ops::Activation;

use super::ops::lowp::Packed;
use super::ops::{self, Kernels};
use super::weights::Weights;
use crate::error::{Error, Result};
use candle_core::{D, Tensor};
use std::sync::Arc;

/// Model width of every attention block.
pub const D_MODEL: usize = 256;
/// Attention heads of every attention block.
pub const HEADS: usize = 8;
/// Feed-forward width of every attention block.
pub const D_FF: usize = 4 * D_MODEL;
/// LayerNorm epsilon (PyTorch's default).
const LN_EPS: f64 = 1e-5;

/// `nn.Linear` over inputs of any rank (the weight is kept transposed for the GEMM, and
/// packed for the weights' [`super::ops::Precision`] when that is not f32).
#[derive(Clone)]
pub struct Linear {
    weight_t: Tensor,
    bias: Tensor,
    packed: Option<Arc<Packed>>,
    kernels: Kernels,
}

impl Linear {
    /// Loads `weight` `[out, in]` and `bias` `[out]` under `w`.
    pub fn new(w: &Weights, inp: usize, out: usize) -> Result<Self> {
        let weight = w.get("weight", &[out, inp])?;
        let bias = w.get("bias", &[out])?;
        Self::from_parts(w, "", &weight, &bias)
    }

    /// From an explicit weight `[out, in]` and bias `[out]` (slices of a packed projection),
    /// named `name` under `w` (for [`Weights::layer_precisions`]).
    pub fn from_parts(w: &Weights, name: &str, weight: &Tensor, bias: &Tensor) -> Result<Self> {
        let weight_t = weight.t()?.contiguous()?;
        let bias = bias.contiguous()?;
        Ok(Linear {
            packed: w.packing(name, &weight_t, &bias)?,
            weight_t,
            bias,
            kernels: w.kernels(),
        })
    }

    /// `x @ weightᵀ + bias` over the last dimension.
    pub fn forward(&self, x: &Tensor) -> Result<Tensor> {
        self.forward_act(x, None)
    }

    /// `act(x @ weightᵀ + bias)`: one fused GEMM on the CPU.
    pub fn forward_act(&self, x: &Tensor, act: Option<Activation>) -> Result<Tensor> {
        let packed = self.packed.as_deref();
        ops::linear(x, &self.weight_t, &self.bias, packed, act, self.kernels)
    }
}

/// An `nn.Sequential` of Linear layers with one activation between them (dropouts are
/// inactive at inference). `layers` gives each Linear's index in the Sequential and its sizes.
#[derive(Clone)]
pub struct Mlp {
    layers: Vec<Linear>,
    act: Activation,
}

impl Mlp {
    /// Loads the Linears at `(index, in, out)` under `w`.
    pub fn new(w: &Weights, layers: &[(usize, usize, usize)], act: Activation) -> Result<Self> {
        let layers = layers
            .iter()
            .map(|&(i, inp, out)| Linear::new(&w.pp(i), inp, out))
            .collect::<Result<_>>()?;
        Ok(Mlp { layers, act })
    }

    /// The dtype of the layers' weights (f32 for none).
    pub fn dtype(&self) -> candle_core::DType {
        self.layers
            .first()
            .map_or(candle_core::DType::F32, |l| l.weight_t.dtype())
    }

    /// The same layers with their weights in `dtype`.
    pub fn to_dtype(&self, dtype: candle_core::DType) -> Result<Self> {
        let layers = self
            .layers
            .iter()
            .map(|l| {
                Ok(Linear {
                    weight_t: l.weight_t.to_dtype(dtype)?,
                    bias: l.bias.to_dtype(dtype)?,
                    packed: None,
                    kernels: l.kernels,
                })
            })
            .collect::<Result<_>>()?;
        Ok(Mlp {
            layers,
            act: self.act,
        })
    }

    /// `forward(x)` then its maximum over dimension `rank − 2` (the reference's `max(dim)` over
    /// time after a per-step MLP). On the CPU one fused kernel, so the per-step activation is
    /// never stored whole.
    pub fn forward_max(&self, x: &Tensor) -> Result<Tensor> {
        let kernels = self
            .layers
            .first()
            .map_or(Kernels::CandleOnly, |l| l.kernels);
        let last = self.layers.len().saturating_sub(1);
        let layers: Vec<ops::DenseLayer<'_>> = self
            .layers
            .iter()
            .enumerate()
            .map(|(i, l)| {
                let act = (i < last).then_some(self.act);
                (&l.weight_t, &l.bias, l.packed.as_deref(), act)
            })
            .collect();
        ops::mlp_max(x, &layers, kernels)
    }

    /// Linear, activation, Linear, ... (no activation after the last).
    pub fn forward(&self, x: &Tensor) -> Result<Tensor> {
        let mut x = x.clone();
        let last = self.layers.len().saturating_sub(1);
        for (i, layer) in self.layers.iter().enumerate() {
            x = layer.forward_act(&x, (i < last).then_some(self.act))?;
        }
        Ok(x)
    }
}

/// `nn.Embedding`.
#[derive(Clone)]
pub struct Embedding {
    weight: Tensor,
}

impl Embedding {
    /// Loads `weight` `[n, dim]`.
    pub fn new(w: &Weights, n: usize, dim: usize) -> Result<Self> {
        Ok(Embedding {
            // Rows are looked up: row-major (the store keeps matrices column-major).
            weight: w.get("weight", &[n, dim])?.contiguous()?,
        })
    }

    /// The whole table `[n, dim]`.
    pub fn table(&self) -> &Tensor {
        &self.weight
    }

    /// Looks up u32 `indices` of any shape → `[..., dim]`.
    pub fn forward(&self, indices: &Tensor) -> Result<Tensor> {
        let mut dims = indices.dims().to_vec();
        dims.push(self.weight.dim(1)?);
        Ok(self
            .weight
            .index_select(&indices.flatten_all()?, 0)?
            .reshape(dims)?)
    }
}

/// `nn.LayerNorm(256)` (eps 1e-5).
#[derive(Clone)]
pub struct LayerNorm {
    weight: Tensor,
    bias: Tensor,
    kernels: Kernels,
}

impl LayerNorm {
    /// Loads `weight` and `bias` `[256]`.
    pub fn new(w: &Weights) -> Result<Self> {
        Ok(LayerNorm {
            weight: w.get("weight", &[D_MODEL])?,
            bias: w.get("bias", &[D_MODEL])?,
            kernels: w.kernels(),
        })
    }

    /// Normalises over the last dimension.
    pub fn forward(&self, x: &Tensor) -> Result<Tensor> {
        self.normalise(x, None)
    }

    /// `forward(x + residual)`: on the CPU the sum is formed row by row inside the kernel.
    pub fn forward_residual(&self, x: &Tensor, residual: &Tensor) -> Result<Tensor> {
        self.normalise(x, Some(residual))
    }

    fn normalise(&self, x: &Tensor, residual: Option<&Tensor>) -> Result<Tensor> {
        ops::layer_norm(x, residual, &self.weight, &self.bias, LN_EPS, self.kernels)
    }
}

/// One `nn.LSTM` layer (gate order i, f, g, o; `bias_ih` and `bias_hh` both applied): the
/// input projection with both biases, and the recurrent one (whose bias is zero).
#[derive(Clone)]
struct LstmLayer {
    input: Linear,
    hidden: Linear,
}

/// A multi-layer `nn.LSTM(batch_first=True)` run over all sequences of a batch at once.
#[derive(Clone)]
pub struct Lstm {
    layers: Vec<LstmLayer>,
}

impl Lstm {
    /// Loads `num_layers` layers (`weight_ih_l{k}`, `weight_hh_l{k}`, `bias_ih_l{k}`,
    /// `bias_hh_l{k}`).
    pub fn new(w: &Weights, inp: usize, hidden: usize, num_layers: usize) -> Result<Self> {
        let layers = (0..num_layers)
            .map(|k| {
                let inp = if k == 0 { inp } else { hidden };
                let w_ih = w.get(&format!("weight_ih_l{k}"), &[4 * hidden, inp])?;
                let w_hh = w.get(&format!("weight_hh_l{k}"), &[4 * hidden, hidden])?;
                let b_ih = w.get(&format!("bias_ih_l{k}"), &[4 * hidden])?;
                let b_hh = w.get(&format!("bias_hh_l{k}"), &[4 * hidden])?;
                let no_bias = b_hh.zeros_like()?;
                Ok(LstmLayer {
                    input: Linear::from_parts(
                        w,
                        &format!("weight_ih_l{k}"),
                        &w_ih,
                        &(b_ih + b_hh)?,
                    )?,
                    hidden: Linear::from_parts(w, &format!("weight_hh_l{k}"), &w_hh, &no_bias)?,
                })
            })
            .collect::<Result<_>>()?;
        Ok(Lstm { layers })
    }

    /// `x` `[N, T, in]` → the last layer's output at every step `[N, T, hidden]`.
    ///
    /// Each layer projects every step's input in one GEMM, then steps the recurrence: one GEMM
    /// for `h @ W_hhᵀ` per step and the gate arithmetic in one pass over the batch.
    pub fn forward(&self, x: &Tensor) -> Result<Tensor> {
        let mut seq = x.clone();
        for layer in &self.layers {
            seq = layer.forward(&seq)?;
        }
        Ok(seq)
    }
}

impl LstmLayer {
    fn forward(&self, seq: &Tensor) -> Result<Tensor> {
        let input = (
            &self.input.weight_t,
            &self.input.bias,
            self.input.packed.as_deref(),
        );
        let hidden = (&self.hidden.weight_t, self.hidden.packed.as_deref());
        ops::lstm_layer(seq, input, hidden, self.input.kernels)
    }
}

/// An additive key-padding bias from a mask (1 = padding): 0 for valid keys, −∞ for padding,
/// as PyTorch turns a boolean `key_padding_mask` into. `[B, L]` → `[B, 1, 1, L]`.
pub fn key_padding_bias(mask: &Tensor) -> Result<Tensor> {
    let (b, l) = mask.dims2()?;
    let zeros = Tensor::zeros((b, l), candle_core::DType::F32, mask.device())?;
    let neg = Tensor::full(f32::NEG_INFINITY, (b, l), mask.device())?;
    Ok(mask
        .ne(0.0f32)?
        .where_cond(&neg, &zeros)?
        .reshape((b, 1, 1, l))?)
}

/// `nn.MultiheadAttention(256, 8, batch_first=True)` with a packed `in_proj`.
#[derive(Clone)]
pub struct MultiheadAttention {
    projections: Projections,
    out_proj: Linear,
    kernels: Kernels,
}

/// The input projections one use of the attention needs, and only those: self-attention
/// projects its input once through the packed `[768, 256]` matrix (which shares the loaded
/// weight's storage); cross-attention projects the query and the keys/values apart, each
/// through its own `[256, 256]` part (a copy each).
#[derive(Clone)]
enum Projections {
    Packed(Linear),
    Separate { q: Linear, k: Linear, v: Linear },
}

impl MultiheadAttention {
    /// Loads `in_proj_weight` `[768, 256]`, `in_proj_bias` `[768]` and `out_proj` for
    /// [`MultiheadAttention::self_attention`].
    pub fn new(w: &Weights) -> Result<Self> {
        let (in_w, in_b) = Self::in_proj(w)?;
        Ok(MultiheadAttention {
            projections: Projections::Packed(Linear::from_parts(w, "in_proj", &in_w, &in_b)?),
            out_proj: Linear::new(&w.pp("out_proj"), D_MODEL, D_MODEL)?,
            kernels: w.kernels(),
        })
    }

    /// Loads the same weights as [`MultiheadAttention::new`] for
    /// [`MultiheadAttention::cross_attention`].
    pub fn new_cross(w: &Weights) -> Result<Self> {
        let (in_w, in_b) = Self::in_proj(w)?;
        let part = |i: usize| -> Result<Linear> {
            Linear::from_parts(
                w,
                ["in_proj.q", "in_proj.k", "in_proj.v"][i],
                &in_w.narrow(0, i * D_MODEL, D_MODEL)?,
                &in_b.narrow(0, i * D_MODEL, D_MODEL)?,
            )
        };
        Ok(MultiheadAttention {
            projections: Projections::Separate {
                q: part(0)?,
                k: part(1)?,
                v: part(2)?,
            },
            out_proj: Linear::new(&w.pp("out_proj"), D_MODEL, D_MODEL)?,
            kernels: w.kernels(),
        })
    }

    fn in_proj(w: &Weights) -> Result<(Tensor, Tensor)> {
        Ok((
            w.get("in_proj_weight", &[3 * D_MODEL, D_MODEL])?,
            w.get("in_proj_bias", &[3 * D_MODEL])?,
        ))
    }

    fn attend(&self, q: &Tensor, k: &Tensor, v: &Tensor, bias: Option<&Tensor>) -> Result<Tensor> {
        let heads = ops::attention(q, k, v, bias, HEADS, self.kernels)?;
        self.out_proj.forward(&heads)
    }

    /// Self-attention of `x` `[B, L, 256]`; `bias` from [`key_padding_bias`].
    pub fn self_attention(&self, x: &Tensor, bias: Option<&Tensor>) -> Result<Tensor> {
        let Projections::Packed(qkv) = &self.projections else {
            return Err(Error::Internal(
                "self-attention on an attention loaded for cross-attention".into(),
            ));
        };
        let qkv = qkv.forward(x)?;
        let q = qkv.narrow(D::Minus1, 0, D_MODEL)?;
        let k = qkv.narrow(D::Minus1, D_MODEL, D_MODEL)?;
        let v = qkv.narrow(D::Minus1, 2 * D_MODEL, D_MODEL)?;
        self.attend(&q, &k, &v, bias)
    }

    /// Attention of `query` `[B, Lq, 256]` over `kv` `[B, Lk, 256]` (key = value = `kv`).
    pub fn cross_attention(
        &self,
        query: &Tensor,
        kv: &Tensor,
        bias: Option<&Tensor>,
    ) -> Result<Tensor> {
        let Projections::Separate { q, k, v } = &self.projections else {
            return Err(Error::Internal(
                "cross-attention on an attention loaded for self-attention".into(),
            ));
        };
        let q = q.forward(query)?;
        let k = k.forward(kv)?;
        let v = v.forward(kv)?;
        self.attend(&q, &k, &v, bias)
    }
}

/// The feed-forward of the reference's transformer blocks: Linear, GELU (erf), Linear.
fn ffn(w: &Weights, first: &str, second: &str) -> Result<(Linear, Linear)> {
    Ok((
        Linear::new(&w.pp(first), D_MODEL, D_FF)?,
        Linear::new(&w.pp(second), D_FF, D_MODEL)?,
    ))
}

fn ffn_forward(ffn: &(Linear, Linear), x: &Tensor) -> Result<Tensor> {
    ffn.1
        .forward(&ffn.0.forward_act(x, Some(Activation::Gelu))?)
}

/// The reference's `SelfTransformer`: `norm_1(attn + x)`, then `norm_2(ffn + ·)`.
#[derive(Clone)]
pub struct SelfTransformer {
    self_attention: MultiheadAttention,
    norm_1: LayerNorm,
    norm_2: LayerNorm,
    ffn: (Linear, Linear),
}

impl SelfTransformer {
    /// Loads `self_attention`, `norm_1`, `norm_2`, `ffn.0`, `ffn.3`.
    pub fn new(w: &Weights) -> Result<Self> {
        Ok(SelfTransformer {
            self_attention: MultiheadAttention::new(&w.pp("self_attention"))?,
            norm_1: LayerNorm::new(&w.pp("norm_1"))?,
            norm_2: LayerNorm::new(&w.pp("norm_2"))?,
            ffn: ffn(w, "ffn.0", "ffn.3")?,
        })
    }

    /// `x` `[B, L, 256]`, `bias` from [`key_padding_bias`].
    pub fn forward(&self, x: &Tensor, bias: Option<&Tensor>) -> Result<Tensor> {
        let attn = self.self_attention.self_attention(x, bias)?;
        let attn = self.norm_1.forward_residual(&attn, x)?;
        self.norm_2
            .forward_residual(&ffn_forward(&self.ffn, &attn)?, &attn)
    }
}

/// The reference's `CrossTransformer`: `norm_1(attn)` — no residual from the query — then
/// `norm_2(ffn + ·)`.
#[derive(Clone)]
pub struct CrossTransformer {
    cross_attention: MultiheadAttention,
    norm_1: LayerNorm,
    norm_2: LayerNorm,
    ffn: (Linear, Linear),
}

impl CrossTransformer {
    /// Loads `cross_attention`, `norm_1`, `norm_2`, `ffn.0`, `ffn.3`.
    pub fn new(w: &Weights) -> Result<Self> {
        Ok(CrossTransformer {
            cross_attention: MultiheadAttention::new_cross(&w.pp("cross_attention"))?,
            norm_1: LayerNorm::new(&w.pp("norm_1"))?,
            norm_2: LayerNorm::new(&w.pp("norm_2"))?,
            ffn: ffn(w, "ffn.0", "ffn.3")?,
        })
    }

    /// `query` `[B, Lq, 256]` over `kv` `[B, Lk, 256]`.
    pub fn forward(&self, query: &Tensor, kv: &Tensor, bias: Option<&Tensor>) -> Result<Tensor> {
        let attn = self.cross_attention.cross_attention(query, kv, bias)?;
        let attn = self.norm_1.forward(&attn)?;
        self.norm_2
            .forward_residual(&ffn_forward(&self.ffn, &attn)?, &attn)
    }
}

/// `nn.TransformerEncoderLayer(256, 8, 1024, gelu, batch_first=True)`, post-norm.
#[derive(Clone)]
pub struct TransformerEncoderLayer {
    self_attn: MultiheadAttention,
    norm1: LayerNorm,
    norm2: LayerNorm,
    ffn: (Linear, Linear),
}

impl TransformerEncoderLayer {
    /// Loads `self_attn`, `linear1`, `linear2`, `norm1`, `norm2`.
    pub fn new(w: &Weights) -> Result<Self> {
        Ok(TransformerEncoderLayer {
            self_attn: MultiheadAttention::new(&w.pp("self_attn"))?,
            norm1: LayerNorm::new(&w.pp("norm1"))?,
            norm2: LayerNorm::new(&w.pp("norm2"))?,
            ffn: ffn(w, "linear1", "linear2")?,
        })
    }

    /// `x` `[B, L, 256]`, `bias` from [`key_padding_bias`].
    pub fn forward(&self, x: &Tensor, bias: Option<&Tensor>) -> Result<Tensor> {
        let x = self
            .norm1
            .forward_residual(x, &self.self_attn.self_attention(x, bias)?)?;
        self.norm2
            .forward_residual(&x, &ffn_forward(&self.ffn, &x)?)
    }
}
