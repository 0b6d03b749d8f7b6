//! The building blocks the reference takes from `torch.nn`: Linear, Sequential MLPs,
//! Embedding, LayerNorm, a two-layer LSTM, MultiheadAttention, and the reference's
//! `SelfTransformer` / `CrossTransformer` / `nn.TransformerEncoderLayer` blocks.

use super::kernels::Kernels;
use super::weights::Weights;
use crate::error::{Error, Result};
use candle_core::{D, IndexOp, Tensor};

/// Model width of every attention block.
pub const D_MODEL: usize = 256;
/// Attention heads of every attention block.
pub const HEADS: usize = 8;
/// Feed-forward width of every attention block.
pub const D_FF: usize = 4 * D_MODEL;
/// LayerNorm epsilon (PyTorch's default).
const LN_EPS: f64 = 1e-5;

/// `nn.Linear` over inputs of any rank (the weight is kept transposed for the GEMM).
#[derive(Clone)]
pub struct Linear {
    weight_t: Tensor,
    bias: Tensor,
    out: usize,
    kernels: Kernels,
}

impl Linear {
    /// Loads `weight` `[out, in]` and `bias` `[out]` under `w`.
    pub fn new(w: &Weights, inp: usize, out: usize) -> Result<Self> {
        let weight_t = w.get("weight", &[out, inp])?.t()?.contiguous()?;
        let bias = w.get("bias", &[out])?;
        Ok(Linear {
            weight_t,
            bias,
            out,
            kernels: w.kernels(),
        })
    }

    /// From an explicit weight `[out, in]` and bias `[out]` (slices of a packed projection).
    pub fn from_parts(weight: &Tensor, bias: &Tensor, kernels: Kernels) -> Result<Self> {
        let out = weight.dim(0)?;
        Ok(Linear {
            weight_t: weight.t()?.contiguous()?,
            bias: bias.clone(),
            out,
            kernels,
        })
    }

    /// `x @ weightᵀ + bias` over the last dimension.
    pub fn forward(&self, x: &Tensor) -> Result<Tensor> {
        self.forward_act(x, None)
    }

    /// `act(x @ weightᵀ + bias)`: one fused GEMM on the CPU.
    pub fn forward_act(&self, x: &Tensor, act: Option<Activation>) -> Result<Tensor> {
        let x = x.contiguous()?;
        if self.kernels.fast()
            && let Some(y) = super::kernels::linear(&x, &self.weight_t, &self.bias, act)?
        {
            return Ok(y);
        }
        self.kernels.declined("linear")?;
        let y = self.forward_generic(&x)?;
        match act {
            Some(act) => act.apply(&y),
            None => Ok(y),
        }
    }

    fn forward_generic(&self, x: &Tensor) -> Result<Tensor> {
        let dims = x.dims();
        let inp = dims[dims.len() - 1];
        let rows = x.elem_count() / inp.max(1);
        let y = x
            .reshape((rows, inp))?
            .matmul(&self.weight_t)?
            .broadcast_add(&self.bias)?;
        let mut out_dims = dims.to_vec();
        *out_dims.last_mut().unwrap_or(&mut 0) = self.out;
        Ok(y.reshape(out_dims)?)
    }
}

/// The activation between the layers of an [`Mlp`].
#[derive(Clone, Copy, Debug)]
pub enum Activation {
    /// `nn.ReLU`
    Relu,
    /// `nn.ELU` (alpha 1)
    Elu,
    /// `nn.GELU` / `F.gelu`: the exact (erf) form.
    Gelu,
}

impl Activation {
    fn apply(self, x: &Tensor) -> Result<Tensor> {
        Ok(match self {
            Activation::Relu => x.relu()?,
            Activation::Elu => x.elu(1.0)?,
            Activation::Gelu => x.gelu_erf()?,
        })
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

    /// The same layers with their weights in `dtype`.
    pub fn to_dtype(&self, dtype: candle_core::DType) -> Result<Self> {
        let layers = self
            .layers
            .iter()
            .map(|l| {
                Ok(Linear {
                    weight_t: l.weight_t.to_dtype(dtype)?,
                    bias: l.bias.to_dtype(dtype)?,
                    out: l.out,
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
        if kernels.fast() {
            let layers: Vec<super::kernels::DenseLayer<'_>> = self
                .layers
                .iter()
                .enumerate()
                .map(|(i, l)| (&l.weight_t, &l.bias, (i < last).then_some(self.act)))
                .collect();
            if let Some(y) = super::kernels::mlp_max(x, &layers)? {
                return Ok(y);
            }
        }
        kernels.declined("mlp_max")?;
        super::kernels::max_over(&self.forward(x)?, x.rank() - 2, kernels)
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
        let x = x.contiguous()?;
        if self.kernels.fast()
            && let Some(y) =
                super::kernels::layer_norm(&x, residual, &self.weight, &self.bias, LN_EPS)?
        {
            return Ok(y);
        }
        self.kernels.declined("layer_norm")?;
        match residual {
            Some(r) => self.forward_generic(&(x + r)?),
            None => self.forward_generic(&x),
        }
    }

    fn forward_generic(&self, x: &Tensor) -> Result<Tensor> {
        let mean = x.mean_keepdim(D::Minus1)?;
        let centred = x.broadcast_sub(&mean)?;
        let var = centred.sqr()?.mean_keepdim(D::Minus1)?;
        let normed = centred.broadcast_div(&(var + LN_EPS)?.sqrt()?)?;
        Ok(normed
            .broadcast_mul(&self.weight)?
            .broadcast_add(&self.bias)?)
    }
}

/// One `nn.LSTM` layer (gate order i, f, g, o; `bias_ih` and `bias_hh` both applied).
#[derive(Clone)]
struct LstmLayer {
    input: Linear,
    hidden_t: Tensor,
    hidden: usize,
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
                Ok(LstmLayer {
                    input: Linear::from_parts(&w_ih, &(b_ih + b_hh)?, w.kernels())?,
                    hidden_t: w_hh.t()?.contiguous()?,
                    hidden,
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
        if self.input.kernels.fast()
            && let Some(out) = super::kernels::lstm_layer(
                seq,
                (&self.input.weight_t, &self.input.bias),
                &self.hidden_t,
            )?
        {
            return Ok(out);
        }
        self.input.kernels.declined("lstm_layer")?;
        let gates = self.input.forward(seq)?; // [N, T, 4H], both biases in
        self.forward_generic(&gates)
    }

    /// The recurrence with candle ops, for devices and dtypes without a CPU kernel.
    fn forward_generic(&self, gates: &Tensor) -> Result<Tensor> {
        let (n, t, _) = gates.dims3()?;
        let hs = self.hidden;
        let mut h = Tensor::zeros((n, hs), gates.dtype(), gates.device())?;
        let mut c = h.clone();
        let mut out = Vec::with_capacity(t);
        for step in 0..t {
            let mut g = gates.i((.., step))?;
            if step > 0 {
                g = (g + h.matmul(&self.hidden_t)?)?;
            }
            let gate = |k: usize| g.narrow(D::Minus1, k * hs, hs);
            let i = candle_nn::ops::sigmoid(&gate(0)?)?;
            let f = candle_nn::ops::sigmoid(&gate(1)?)?;
            let cand = gate(2)?.tanh()?;
            let o = candle_nn::ops::sigmoid(&gate(3)?)?;
            c = (f.mul(&c)? + i.mul(&cand)?)?;
            h = o.mul(&c.tanh()?)?;
            out.push(h.clone());
        }
        Ok(Tensor::stack(&out, 1)?)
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
            projections: Projections::Packed(Linear::from_parts(&in_w, &in_b, w.kernels())?),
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
                &in_w.narrow(0, i * D_MODEL, D_MODEL)?,
                &in_b.narrow(0, i * D_MODEL, D_MODEL)?,
                w.kernels(),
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

    fn heads(x: &Tensor) -> Result<Tensor> {
        let (b, l, _) = x.dims3()?;
        Ok(x.reshape((b, l, HEADS, D_MODEL / HEADS))?
            .transpose(1, 2)?
            .contiguous()?)
    }

    fn attend(&self, q: &Tensor, k: &Tensor, v: &Tensor, bias: Option<&Tensor>) -> Result<Tensor> {
        if self.kernels.fast()
            && let Some(out) = super::kernels::attention(q, k, v, bias, HEADS)?
        {
            return self.out_proj.forward(&out);
        }
        self.kernels.declined("attention")?;
        self.out_proj.forward(&Self::attend_generic(q, k, v, bias)?)
    }

    /// The heads' attention with candle ops, for devices and dtypes without a CPU kernel.
    fn attend_generic(q: &Tensor, k: &Tensor, v: &Tensor, bias: Option<&Tensor>) -> Result<Tensor> {
        let (b, lq, _) = q.dims3()?;
        let scale = 1.0 / ((D_MODEL / HEADS) as f64).sqrt();
        let (q, k, v) = (Self::heads(q)?, Self::heads(k)?, Self::heads(v)?);
        let mut scores = (q.matmul(&k.t()?)? * scale)?;
        if let Some(bias) = bias {
            scores = scores.broadcast_add(&bias.to_dtype(scores.dtype())?)?;
        }
        let attn = candle_nn::ops::softmax_last_dim(&scores)?;
        Ok(attn
            .matmul(&v)?
            .transpose(1, 2)?
            .reshape((b, lq, D_MODEL))?)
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

#[cfg(test)]
mod tests {
    use super::*;
    use candle_core::{DType, Device};
    use std::collections::HashMap;

    /// The CPU kernel and the candle-ops recurrence are two implementations of the same
    /// equations: they must agree (the kernel serves f32/f64 on the CPU, the other the rest).
    #[test]
    fn lstm_kernel_matches_the_generic_recurrence() -> Result<()> {
        let dev = Device::Cpu;
        let (inp, hs, n, t) = (8, 16, 12, 7);
        let mut tensors = HashMap::new();
        for (k, name, shape) in [
            (1.0, "weight_ih_l0", vec![4 * hs, inp]),
            (2.0, "weight_hh_l0", vec![4 * hs, hs]),
            (3.0, "bias_ih_l0", vec![4 * hs]),
            (4.0, "bias_hh_l0", vec![4 * hs]),
        ] {
            let len: usize = shape.iter().product();
            let values: Vec<f32> = (0..len)
                .map(|j| ((j as f32 * 0.37 + k).sin()) * 0.4)
                .collect();
            tensors.insert(name.to_string(), Tensor::from_vec(values, shape, &dev)?);
        }
        // `Required`: the fast side must be the kernel (a declined kernel is an error).
        let w = Weights::from_tensors(tensors, DType::F32, &dev)?.with_kernels(Kernels::Required);
        let lstm = Lstm::new(&w, inp, hs, 1)?;
        let x: Vec<f32> = (0..n * t * inp)
            .map(|j| (j as f32 * 0.11).cos() * 2.0)
            .collect();
        let x = Tensor::from_vec(x, (n, t, inp), &dev)?;
        let layer = &lstm.layers[0];
        let gates = layer.input.forward(&x)?;
        let fast = layer.forward(&x)?;
        let generic = layer.forward_generic(&gates)?;
        let diff = (fast - generic)?.abs()?.max_all()?.to_scalar::<f32>()?;
        assert!(diff < 1e-6, "kernel and generic LSTM differ by {diff}");
        Ok(())
    }

    fn values(len: usize, k: f32) -> Vec<f32> {
        (0..len)
            .map(|j| ((j as f32 * 0.37 + k).sin()) * 0.4)
            .collect()
    }

    /// The fused MLP + max kernel against the same layers run one by one and then reduced: the
    /// same dot products, so bit for bit, over a group count that is not a multiple of the
    /// kernel's task size and with a NaN in one input (whatever the layers make of it, both
    /// ways must make the same).
    #[test]
    fn mlp_max_matches_layer_by_layer() -> Result<()> {
        let dev = Device::Cpu;
        let (inp, hidden, out, steps, groups) = (10, 64, 32, 80, 7);
        let mut tensors = HashMap::new();
        for (k, name, shape) in [
            (1.0, "0.weight", vec![hidden, inp]),
            (2.0, "0.bias", vec![hidden]),
            (3.0, "2.weight", vec![out, hidden]),
            (4.0, "2.bias", vec![out]),
        ] {
            let len = shape.iter().product();
            tensors.insert(
                name.to_string(),
                Tensor::from_vec(values(len, k), shape, &dev)?,
            );
        }
        let mut x = values(groups * steps * inp, 5.0);
        x[3 * steps * inp + 17] = f32::NAN; // group 3, step 1
        let x = Tensor::from_vec(x, (1, groups, steps, inp), &dev)?;
        let layers = [(0, inp, hidden), (2, hidden, out)];
        for kernels in [Kernels::Required, Kernels::CandleOnly] {
            let w = Weights::from_tensors(tensors.clone(), DType::F32, &dev)?.with_kernels(kernels);
            let mlp = Mlp::new(&w, &layers, Activation::Relu)?;
            let fused = mlp.forward_max(&x)?;
            let stepwise = mlp.forward(&x)?.max(2)?;
            assert_eq!(fused.dims(), &[1, groups, out]);
            let (a, b) = (
                fused.flatten_all()?.to_vec1::<f32>()?,
                stepwise.flatten_all()?.to_vec1::<f32>()?,
            );
            for (i, (a, b)) in a.iter().zip(&b).enumerate() {
                let same = a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan());
                assert!(same, "{kernels:?} at {i}: {a} vs {b}");
            }
        }
        Ok(())
    }

    /// `norm(x + residual)` in the kernel against the candle ops (f32 statistics there, f64 in
    /// the kernel: equal within float32 rounding).
    #[test]
    fn layer_norm_residual_matches_the_candle_ops() -> Result<()> {
        let dev = Device::Cpu;
        let rows = 37;
        let mut tensors = HashMap::new();
        tensors.insert(
            "weight".to_string(),
            Tensor::from_vec(values(D_MODEL, 1.0), D_MODEL, &dev)?,
        );
        tensors.insert(
            "bias".to_string(),
            Tensor::from_vec(values(D_MODEL, 2.0), D_MODEL, &dev)?,
        );
        let x = Tensor::from_vec(values(rows * D_MODEL, 3.0), (rows, D_MODEL), &dev)?;
        let r = (Tensor::from_vec(values(rows * D_MODEL, 4.0), (rows, D_MODEL), &dev)? * 3.0)?;
        let norm = |kernels| -> Result<LayerNorm> {
            LayerNorm::new(
                &Weights::from_tensors(tensors.clone(), DType::F32, &dev)?.with_kernels(kernels),
            )
        };
        let fast = norm(Kernels::Required)?.forward_residual(&x, &r)?;
        let slow = norm(Kernels::CandleOnly)?.forward(&(&x + &r)?)?;
        let diff = (fast - slow)?.abs()?.max_all()?.to_scalar::<f32>()?;
        assert!(diff < 2e-6, "residual LayerNorm differs by {diff}");
        Ok(())
    }

    /// The attention kernel against the candle-ops path, on column views of a packed
    /// projection (as self-attention passes them) with a padded key.
    #[test]
    fn attention_kernel_matches_the_generic_attention() -> Result<()> {
        let dev = Device::Cpu;
        let (b, l) = (3, 9);
        let values: Vec<f32> = (0..b * l * 3 * D_MODEL)
            .map(|j| (j as f32 * 0.013).sin())
            .collect();
        let qkv = Tensor::from_vec(values, (b, l, 3 * D_MODEL), &dev)?;
        let q = qkv.narrow(D::Minus1, 0, D_MODEL)?;
        let k = qkv.narrow(D::Minus1, D_MODEL, D_MODEL)?;
        let v = qkv.narrow(D::Minus1, 2 * D_MODEL, D_MODEL)?;
        let mut mask = vec![0f32; b * l];
        mask[l - 1] = 1.0;
        mask[2 * l + 3] = 1.0;
        let bias = key_padding_bias(&Tensor::from_vec(mask, (b, l), &dev)?)?;
        for bias in [None, Some(&bias)] {
            let fast = super::super::kernels::attention(&q, &k, &v, bias, HEADS)?;
            let Some(fast) = fast else {
                panic!("the kernel declined a CPU f32 attention");
            };
            let generic = MultiheadAttention::attend_generic(&q, &k, &v, bias)?;
            let diff = (fast - generic)?.abs()?.max_all()?.to_scalar::<f32>()?;
            assert!(diff < 1e-6, "kernel and generic attention differ by {diff}");
        }
        // Views the kernel cannot read row by row (a batch broadcast, rows of a transpose)
        // must be declined or computed right, never read as if they were laid out in rows.
        let shared = qkv.narrow(0, 0, 1)?.narrow(D::Minus1, D_MODEL, D_MODEL)?;
        let broadcast = shared.broadcast_as((b, l, D_MODEL))?;
        let square = Tensor::from_vec(
            (0..b * D_MODEL * D_MODEL)
                .map(|j| (j as f32 * 0.007).cos())
                .collect::<Vec<_>>(),
            (b, D_MODEL, D_MODEL),
            &dev,
        )?;
        let transposed = square.transpose(1, 2)?.narrow(1, 0, l)?;
        for kv in [&broadcast, &transposed] {
            let generic = MultiheadAttention::attend_generic(&q, kv, kv, Some(&bias))?;
            if let Some(fast) = super::super::kernels::attention(&q, kv, kv, Some(&bias), HEADS)? {
                let diff = (fast - generic)?.abs()?.max_all()?.to_scalar::<f32>()?;
                assert!(diff < 1e-6, "kernel misread a strided view: {diff}");
            }
        }
        // One key per batch row, broadcast from a single row of a larger buffer.
        let q1 = q.narrow(1, 0, 1)?;
        let one = shared.narrow(1, 0, 1)?.broadcast_as((b, 1, D_MODEL))?;
        let generic = MultiheadAttention::attend_generic(&q1, &one, &one, None)?;
        if let Some(fast) = super::super::kernels::attention(&q1, &one, &one, None, HEADS)? {
            let diff = (fast - generic)?.abs()?.max_all()?.to_scalar::<f32>()?;
            assert!(diff < 1e-6, "kernel misread a batch broadcast: {diff}");
        }
        Ok(())
    }

    /// `Kernels::Required` turns a kernel that does not apply (here: f16, which the CPU
    /// kernels do not serve) into an error naming the op; `Auto` falls back to candle's ops.
    #[test]
    fn required_kernels_fail_where_they_do_not_apply() -> Result<()> {
        let dev = Device::Cpu;
        let weight = Tensor::from_vec(values(4 * 3, 1.0), (4, 3), &dev)?.to_dtype(DType::F16)?;
        let bias = Tensor::from_vec(values(4, 2.0), 4, &dev)?.to_dtype(DType::F16)?;
        let x = Tensor::from_vec(values(2 * 3, 3.0), (2, 3), &dev)?.to_dtype(DType::F16)?;
        let required = Linear::from_parts(&weight, &bias, Kernels::Required)?;
        let e = required.forward(&x).err().map(|e| e.to_string());
        let e = e.unwrap_or_default();
        assert!(
            e.contains("Kernels::Required") && e.contains("`linear`"),
            "{e}"
        );
        let auto = Linear::from_parts(&weight, &bias, Kernels::Auto)?;
        assert_eq!(auto.forward(&x)?.dims(), &[2, 4]);
        // f32 on the CPU: the kernel runs, so `Required` succeeds.
        let (weight, bias, x) = (
            weight.to_dtype(DType::F32)?,
            bias.to_dtype(DType::F32)?,
            x.to_dtype(DType::F32)?,
        );
        let required = Linear::from_parts(&weight, &bias, Kernels::Required)?;
        assert_eq!(required.forward(&x)?.dims(), &[2, 4]);
        Ok(())
    }
}
