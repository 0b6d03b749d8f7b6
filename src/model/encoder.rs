//! `Encoder` of `model/JAM.py` and the encoders of `model/modules_JAM.py` it uses:
//! `AgentEncoder`, `LaneEncoder`, `CrosswalkEncoder`, then agent-to-agent attention and the
//! scene transformer (`agent2map_attn`) per target agent — here both target agents at once.

use super::geometry::{inverse_rotate, sine_embed};
use super::layers::{
    Activation, D_MODEL, Embedding, Linear, Lstm, Mlp, SelfTransformer, TransformerEncoderLayer,
    key_padding_bias,
};
use super::ops::{self, Kernels};
use super::weights::Weights;
use crate::error::Result;
use candle_core::{D, DType, IndexOp, Tensor};

/// Points per map segment (`segment_map`'s stride).
const SEGMENT: usize = 10;

/// The heading-centred, rotated copy of `traj` that the reference's "inverse_rotate" helpers
/// make: positions (and velocities) rotated by −heading about the ORIGIN (the translation the
/// reference subtracts is overwritten), headings minus `h0`. `xy_cols`: the (x, y) column pairs
/// to rotate, `heading_cols`: the heading columns to centre.
fn rotate_into_frame(
    traj: &Tensor,
    h0: &Tensor,
    xy_cols: &[usize],
    heading_cols: &[usize],
) -> Result<Tensor> {
    let width = traj.dim(D::Minus1)?;
    let mut cols: Vec<Tensor> = Vec::with_capacity(width);
    let mut c = 0;
    while c < width {
        if xy_cols.contains(&c) {
            cols.push(inverse_rotate(&traj.narrow(D::Minus1, c, 2)?, h0)?);
            c += 2;
        } else if heading_cols.contains(&c) {
            cols.push(traj.narrow(D::Minus1, c, 1)?.broadcast_sub(h0)?);
            c += 1;
        } else {
            cols.push(traj.narrow(D::Minus1, c, 1)?);
            c += 1;
        }
    }
    Ok(Tensor::cat(&cols, D::Minus1)?)
}

/// `[x, y, cos h, sin h]` of the last dimension's columns 0, 1, 2.
fn pose_vector(xyh: &Tensor) -> Result<Tensor> {
    let h = xyh.narrow(D::Minus1, 2, 1)?;
    Ok(Tensor::cat(
        &[xyh.narrow(D::Minus1, 0, 2)?, h.cos()?, h.sin()?],
        D::Minus1,
    )?)
}

/// Truncating `.int()` of a float column as embedding indices.
pub(crate) fn category(col: &Tensor) -> Result<Tensor> {
    Ok(col.to_dtype(DType::U32)?)
}

/// `AgentEncoder`: LSTM over the rotated history + type embedding + sine pose embedding.
pub struct AgentEncoder {
    pre_mlp: Lstm,
    type_emb: Embedding,
}

impl AgentEncoder {
    /// Loads `pre_mlp` (LSTM 8 → 256, 2 layers) and `type_emb` (4 × 256).
    pub fn new(w: &Weights) -> Result<Self> {
        Ok(AgentEncoder {
            pre_mlp: Lstm::new(&w.pp("pre_mlp"), 8, D_MODEL, 2)?,
            type_emb: Embedding::new(&w.pp("type_emb"), 4, D_MODEL)?,
        })
    }

    /// `traj` `[N, T, 9]` → (features `[N, 256]`, cur_pos `[N, 256]`).
    pub fn forward(&self, traj: &Tensor) -> Result<(Tensor, Tensor)> {
        let t = traj.dim(1)?;
        let current = traj.narrow(1, t - 1, 1)?; // [N, 1, 9]
        let h0 = current.narrow(D::Minus1, 2, 1)?;
        let rot = rotate_into_frame(traj, &h0, &[0, 3], &[2])?;
        let cur_pos = sine_embed(&pose_vector(&current.narrow(D::Minus1, 0, 3)?)?)?.squeeze(1)?;
        let lstm = self
            .pre_mlp
            .forward(&rot.narrow(D::Minus1, 0, 8)?.contiguous()?)?;
        let traj_feature = lstm.i((.., t - 1))?;
        let type_feature = self.type_emb.forward(&category(&current.i((.., 0, 8))?)?)?;
        let features = ((traj_feature + type_feature)? + &cur_pos)?;
        Ok((features, cur_pos))
    }
}

/// `LaneEncoder`: per lane point, rotated self/left/right points, speed limit and six
/// categorical embeddings → MLP, plus the sine pose embedding of the lane's first point.
pub struct LaneEncoder {
    self_line: Linear,
    left_line: Linear,
    right_line: Linear,
    speed_limit: Linear,
    /// (column, table): self_type, left_type, right_type, traffic_light_type,
    /// interpolating (column 14), stop_sign (column 15).
    categories: Vec<(usize, Embedding)>,
    line2type_mlp: Mlp,
}

impl LaneEncoder {
    /// Loads the lane encoder's layers.
    pub fn new(w: &Weights) -> Result<Self> {
        let tables = [
            (10, "self_type", 4),
            (11, "left_type", 11),
            (12, "right_type", 11),
            (13, "traffic_light_type", 9),
            (14, "interpolating", 2),
            (15, "stop_sign", 2),
        ];
        Ok(LaneEncoder {
            self_line: Linear::new(&w.pp("self_line"), 3, 128)?,
            left_line: Linear::new(&w.pp("left_line"), 3, 128)?,
            right_line: Linear::new(&w.pp("right_line"), 3, 128)?,
            speed_limit: Linear::new(&w.pp("speed_limit"), 1, 64)?,
            categories: tables
                .iter()
                .map(|&(col, name, n)| Ok((col, Embedding::new(&w.pp(name), n, 64)?)))
                .collect::<Result<_>>()?,
            line2type_mlp: Mlp::new(
                &w.pp("line2type_mlp"),
                &[(0, 512, 384), (2, 384, 256)],
                Activation::Relu,
            )?,
        })
    }

    /// `lanes` `[L, P, 17]` → (features `[L, P, 256]`, cur_pos `[L, 256]`).
    pub fn forward(&self, lanes: &Tensor) -> Result<(Tensor, Tensor)> {
        let (line2type, cur_pos) = self.forward_parts(lanes)?;
        Ok((line2type.broadcast_add(&cur_pos)?, cur_pos.squeeze(1)?))
    }

    /// The features before the pose embedding is added: (`line2type_mlp`'s output
    /// `[L, P, 256]`, cur_pos `[L, 1, 256]`).
    fn forward_parts(&self, lanes: &Tensor) -> Result<(Tensor, Tensor)> {
        let first = lanes.narrow(1, 0, 1)?; // [L, 1, 17]
        let h0 = first.narrow(D::Minus1, 2, 1)?;
        let rot = rotate_into_frame(&lanes.narrow(D::Minus1, 0, 9)?, &h0, &[0, 3, 6], &[2, 5, 8])?;
        let self_line = self.self_line.forward(&rot.narrow(D::Minus1, 0, 3)?)?;
        let left_line = self.left_line.forward(&rot.narrow(D::Minus1, 3, 3)?)?;
        let right_line = self.right_line.forward(&rot.narrow(D::Minus1, 6, 3)?)?;
        let speed_limit = self.speed_limit.forward(&lanes.narrow(D::Minus1, 9, 1)?)?;
        let mut lane_attr: Option<Tensor> = None;
        for (col, table) in &self.categories {
            let e = table.forward(&category(
                &lanes.narrow(D::Minus1, *col, 1)?.squeeze(D::Minus1)?,
            )?)?;
            lane_attr = Some(match lane_attr {
                None => e,
                Some(acc) => (acc + e)?,
            });
        }
        let lane_attr = lane_attr.ok_or_else(|| crate::Error::Internal("no lane tables".into()))?;
        let embedding = Tensor::cat(
            &[self_line, left_line, right_line, speed_limit, lane_attr],
            D::Minus1,
        )?;
        let line2type = self.line2type_mlp.forward(&embedding)?;
        let cur_pos = sine_embed(&pose_vector(&first.narrow(D::Minus1, 0, 3)?)?)?;
        Ok((line2type, cur_pos))
    }
}

/// `CrosswalkEncoder`: rotated points → point net, plus the first point's sine embedding.
pub struct CrosswalkEncoder {
    point_net: Mlp,
}

impl CrosswalkEncoder {
    /// Loads `point_net` (3 → 64 → 128 → 256).
    pub fn new(w: &Weights) -> Result<Self> {
        Ok(CrosswalkEncoder {
            point_net: Mlp::new(
                &w.pp("point_net"),
                &[(0, 3, 64), (2, 64, 128), (4, 128, 256)],
                Activation::Relu,
            )?,
        })
    }

    /// `crosswalks` `[C, P, 3]` → (features `[C, P, 256]`, cur_pos `[C, 256]`).
    pub fn forward(&self, crosswalks: &Tensor) -> Result<(Tensor, Tensor)> {
        let (embedding, cur_pos) = self.forward_parts(crosswalks)?;
        Ok((embedding.broadcast_add(&cur_pos)?, cur_pos.squeeze(1)?))
    }

    /// (`point_net`'s output `[C, P, 256]`, cur_pos `[C, 1, 256]`), not yet added.
    fn forward_parts(&self, crosswalks: &Tensor) -> Result<(Tensor, Tensor)> {
        let first = crosswalks.narrow(1, 0, 1)?;
        let h0 = first.narrow(D::Minus1, 2, 1)?;
        let rot = rotate_into_frame(crosswalks, &h0, &[0], &[2])?;
        let embedding = self.point_net.forward(&rot)?;
        let cur_pos = sine_embed(&pose_vector(&first)?)?;
        Ok((embedding, cur_pos))
    }
}

/// `Encoder.segment_map` of one target agent's map elements: the features `raw + cur_pos`
/// (`raw` `[E, P, 256]`, `cur_pos` `[E, 1, 256]`) zeroed at padding points (x exactly 0 in
/// `map` `[E, P, F]`) and max-pooled over each run of 10 points ([`ops::segment_max`]); a
/// segment is padding when all its points are. Returns (tokens `[E·P/10, 256]`, mask
/// `[E·P/10]`).
fn segment_tokens(
    map: &Tensor,
    raw: &Tensor,
    cur_pos: &Tensor,
    kernels: Kernels,
) -> Result<(Tensor, Tensor)> {
    let (e, p, _) = map.dims3()?;
    let valid: Vec<bool> = map
        .narrow(D::Minus1, 0, 1)?
        .flatten_all()?
        .to_dtype(DType::F32)?
        .to_vec1::<f32>()?
        .iter()
        .map(|&x| x != 0.0)
        .collect();
    let tokens = ops::segment_max(&valid, raw, cur_pos, SEGMENT, kernels)?;
    let mask: Vec<f32> = valid
        .chunks_exact(SEGMENT)
        .map(|s| if s.iter().any(|&v| v) { 0.0 } else { 1.0 })
        .collect();
    Ok((
        tokens,
        Tensor::from_vec(mask, e * p / SEGMENT, map.device())?,
    ))
}

/// What the encoder hands to the decoder.
pub struct EncoderOutput {
    /// `[B, A, T, 9]`: ego then neighbours, as given.
    pub agents: Tensor,
    /// `[B, 2, S, 256]`: the scene transformer's output per target agent.
    pub encodings: Tensor,
    /// `[B, 2, S]`: 1.0 where a token is padding.
    pub masks: Tensor,
    /// Intermediates, for golden tests and inspection; `None` when the pass was asked not to
    /// keep them ([`crate::model::Jam::infer`]).
    pub trace: Option<EncoderTrace>,
}

/// The encoder's intermediates, named as in the golden files' `mid.*`.
pub struct EncoderTrace {
    /// `[B, A, 256]`
    pub agent_features: Tensor,
    /// `[B, A, 256]`
    pub agent_cur_pos: Tensor,
    /// `[B, A]`
    pub agent_mask: Tensor,
    /// `[B, A, 256]`
    pub agent2agent: Tensor,
    /// `[B, 2, 6, 100, 256]`
    pub lane_features: Tensor,
    /// `[B, 2, 6, 256]`
    pub lane_cur_pos: Tensor,
    /// `[B, 2, 4, 50, 256]`
    pub crosswalk_features: Tensor,
    /// `[B, 2, 4, 256]`
    pub crosswalk_cur_pos: Tensor,
    /// `[B, 2, S, 256]`
    pub fusion_input: Tensor,
    /// Each scene-transformer layer's output, `[B, 2, S, 256]`.
    pub agent2map_layers: Vec<Tensor>,
}

/// For each row of the `[N, ...]` tensors `parts` (taken together), the first row equal to it
/// bit for bit.
fn first_of_equal(parts: &[Tensor]) -> Result<Vec<usize>> {
    let rows: Vec<Vec<u32>> = parts
        .iter()
        .map(|p| {
            Ok(p.to_dtype(DType::F32)?
                .flatten_all()?
                .to_vec1::<f32>()?
                .iter()
                .map(|v| v.to_bits())
                .collect())
        })
        .collect::<Result<_>>()?;
    let n = parts.first().map_or(Ok(0), |p| p.dim(0))?;
    let row = |i: usize| {
        rows.iter()
            .map(move |r| &r[i * r.len() / n..(i + 1) * r.len() / n])
    };
    let mut seen: std::collections::HashMap<Vec<&[u32]>, usize> = Default::default();
    Ok((0..n)
        .map(|i| *seen.entry(row(i).collect()).or_insert(i))
        .collect())
}

/// The distinct rows of `x` `[N, ...]` (bit for bit, in first-seen order) and, for each row
/// of `x`, the index of its copy among them (`[N]`, u32): `x = distinct[expand]`.
fn distinct_rows(x: &Tensor) -> Result<(Tensor, Tensor)> {
    let first = first_of_equal(std::slice::from_ref(x))?;
    let mut slot = vec![0u32; first.len()];
    let mut kept = Vec::new();
    for (i, &f) in first.iter().enumerate() {
        slot[i] = match f == i {
            true => {
                kept.push(i as u32);
                (kept.len() - 1) as u32
            }
            false => slot[f],
        };
    }
    let device = x.device();
    let kept = Tensor::new(kept.as_slice(), device)?;
    Ok((
        x.index_select(&kept, 0)?,
        Tensor::new(slot.as_slice(), device)?,
    ))
}

/// One (row, target agent)'s map as scene-transformer tokens, with its intermediates.
#[derive(Clone)]
struct MapTokens {
    /// `[E·P/10 + C·Q/10, 256]`: lane segments then crosswalk segments.
    tokens: Tensor,
    /// `[E·P/10 + C·Q/10]`: 1.0 where a segment is padding.
    mask: Tensor,
    /// `[E, P, 256]`, kept only for the trace.
    lane_features: Option<Tensor>,
    lane_cur_pos: Tensor,
    /// `[C, Q, 256]`, kept only for the trace.
    crosswalk_features: Option<Tensor>,
    crosswalk_cur_pos: Tensor,
}

/// `Encoder`.
pub struct Encoder {
    agent_encoder: AgentEncoder,
    lane_encoder: LaneEncoder,
    crosswalk_encoder: CrosswalkEncoder,
    agent2agent_attn: SelfTransformer,
    agent2map_attn: Vec<TransformerEncoderLayer>,
    kernels: Kernels,
}

impl Encoder {
    /// Loads the encoder with `layers` scene-transformer layers.
    pub fn new(w: &Weights, layers: usize) -> Result<Self> {
        Ok(Encoder {
            agent_encoder: AgentEncoder::new(&w.pp("agent_encoder"))?,
            lane_encoder: LaneEncoder::new(&w.pp("lane_encoder"))?,
            crosswalk_encoder: CrosswalkEncoder::new(&w.pp("crosswalk_encoder"))?,
            agent2agent_attn: SelfTransformer::new(&w.pp("agent2agent_attn"))?,
            agent2map_attn: (0..layers)
                .map(|i| TransformerEncoderLayer::new(&w.pp(format!("agent2map_attn.layers.{i}"))))
                .collect::<Result<_>>()?,
            kernels: w.kernels(),
        })
    }

    /// One target agent's map, `lanes` `[E, P, 17]` and `crosswalks` `[C, Q, 3]`, as tokens;
    /// with `trace`, also the per-point features.
    fn encode_map(&self, lanes: &Tensor, crosswalks: &Tensor, trace: bool) -> Result<MapTokens> {
        let (lane_raw, lane_cur_pos) = self.lane_encoder.forward_parts(lanes)?;
        let (cw_raw, crosswalk_cur_pos) = self.crosswalk_encoder.forward_parts(crosswalks)?;
        let (lane_tokens, lane_mask) =
            segment_tokens(lanes, &lane_raw, &lane_cur_pos, self.kernels)?;
        let (cw_tokens, cw_mask) =
            segment_tokens(crosswalks, &cw_raw, &crosswalk_cur_pos, self.kernels)?;
        let features = |raw: &Tensor, cur_pos: &Tensor| -> Result<Option<Tensor>> {
            Ok(match trace {
                true => Some(raw.broadcast_add(cur_pos)?),
                false => None,
            })
        };
        Ok(MapTokens {
            tokens: Tensor::cat(&[lane_tokens, cw_tokens], 0)?,
            mask: Tensor::cat(&[lane_mask, cw_mask], 0)?,
            lane_features: features(&lane_raw, &lane_cur_pos)?,
            lane_cur_pos: lane_cur_pos.squeeze(1)?,
            crosswalk_features: features(&cw_raw, &crosswalk_cur_pos)?,
            crosswalk_cur_pos: crosswalk_cur_pos.squeeze(1)?,
        })
    }

    /// The scene transformer over one target agent's tokens: its row's `agent2agent`
    /// `[A, 256]` (mask `agent_mask` `[A]`) then its map's tokens. Returns the input, its mask
    /// and every layer's output.
    ///
    /// Only the valid tokens go through the layers. A padding token is never attended to, so
    /// leaving it out changes no valid token's output beyond summation order (its softmax
    /// weight is exactly 0), and its own output reaches no result: every later attention masks
    /// it as a key, and nothing reads it as a query. Its rows are zeros.
    ///
    /// With `trace` every layer's output is kept, else only the last one's.
    fn fuse(
        &self,
        agent2agent: &Tensor,
        agent_mask: &Tensor,
        map: &MapTokens,
        trace: bool,
    ) -> Result<(Tensor, Tensor, Vec<Tensor>)> {
        let input = Tensor::cat(&[agent2agent, &map.tokens], 0)?;
        let mask = Tensor::cat(&[agent_mask, &map.mask], 0)?;
        let (mut tokens, index) = ops::valid_tokens(&input, &mask)?;
        let zeros = input.zeros_like()?;
        let scatter = |tokens: &Tensor| -> Result<Tensor> {
            Ok(zeros.index_add(&index, &tokens.squeeze(0)?, 0)?)
        };
        let mut layers = Vec::new();
        for layer in &self.agent2map_attn {
            tokens = layer.forward(&tokens, None)?;
            if trace {
                layers.push(scatter(&tokens)?);
            }
        }
        if !trace && !self.agent2map_attn.is_empty() {
            layers.push(scatter(&tokens)?);
        }
        Ok((input, mask, layers))
    }

    /// Encodes a batch. `ego` `[B, T, 9]`, `neighbors` `[B, A−1, T, 9]`, `lanes` `[B, 2, E, P, 17]`,
    /// `crosswalks` `[B, 2, C, Q, 3]`. With `trace`, the intermediates are kept in
    /// [`EncoderOutput::trace`]; without, only what the decoder reads is assembled.
    ///
    /// With `share`, inputs that are the same bit for bit are encoded once: the agent
    /// histories (every padding row, and the agents that several rows share) and the
    /// (row, target agent) maps (the ego's, in every pair around it). Each is its own
    /// computation, so sharing changes no result beyond the GEMMs' summation order.
    pub fn forward(
        &self,
        ego: &Tensor,
        neighbors: &Tensor,
        lanes: &Tensor,
        crosswalks: &Tensor,
        trace: bool,
        share: bool,
    ) -> Result<EncoderOutput> {
        let agents = Tensor::cat(&[ego.unsqueeze(1)?, neighbors.clone()], 1)?;
        let (b, a, t, f) = agents.dims4()?;
        let (_, n, e, p, _) = lanes.dims5()?;
        let (_, _, c, q, _) = crosswalks.dims5()?;

        // The agents (every history of every agent in one LSTM call, then agent-to-agent
        // attention) and, at the same time, each (row, target agent)'s map on its own.
        let device = agents.device();
        let agents_part = || -> Result<_> {
            let histories = agents.reshape((b * a, t, f))?;
            let (agent_features, agent_cur_pos) = match share {
                true => {
                    let (unique, expand) = distinct_rows(&histories)?;
                    let (features, cur_pos) = self.agent_encoder.forward(&unique)?;
                    (
                        features.index_select(&expand, 0)?,
                        cur_pos.index_select(&expand, 0)?,
                    )
                }
                false => self.agent_encoder.forward(&histories)?,
            };
            let agent_features = agent_features.reshape((b, a, D_MODEL))?;
            let agent_mask = agents
                .i((.., .., t - 1))?
                .sum(D::Minus1)?
                .eq(0.0f32)?
                .to_dtype(DType::F32)?;
            let agent2agent = self
                .agent2agent_attn
                .forward(&agent_features, Some(&key_padding_bias(&agent_mask)?))?;
            Ok((
                agent_features,
                agent_cur_pos.reshape((b, a, D_MODEL))?,
                agent_mask,
                agent2agent,
            ))
        };
        let maps_part = || -> Result<Vec<MapTokens>> {
            // Each (row, target agent)'s map is its lanes and crosswalks: with `share`, the
            // first of identical maps is encoded, and the others take its tokens.
            let first = match share {
                true => first_of_equal(&[
                    lanes.reshape((b * n, ()))?,
                    crosswalks.reshape((b * n, ()))?,
                ])?,
                false => (0..b * n).collect(),
            };
            let distinct: Vec<usize> = (0..b * n).filter(|&i| first[i] == i).collect();
            let encoded = ops::per_sequence(distinct.len(), device, |d| {
                let i = distinct[d];
                self.encode_map(
                    &lanes.get(i / n)?.get(i % n)?,
                    &crosswalks.get(i / n)?.get(i % n)?,
                    trace,
                )
            })?;
            Ok(first
                .iter()
                .map(|&f| encoded[distinct.partition_point(|&j| j < f)].clone())
                .collect())
        };
        let (agents_out, maps) = if device.is_cpu() {
            rayon::join(agents_part, maps_part)
        } else {
            (agents_part(), maps_part())
        };
        let (agent_features, agent_cur_pos, agent_mask, agent2agent) = agents_out?;
        let maps = maps?;

        // The scene transformer, each (row, target agent) on its own.
        let fused = ops::per_sequence(b * n, device, |i| {
            self.fuse(
                &agent2agent.get(i / n)?,
                &agent_mask.get(i / n)?,
                &maps[i],
                trace,
            )
        })?;
        let stack = |parts: Vec<&Tensor>, dims: &[usize]| -> Result<Tensor> {
            let mut shape = vec![b, n];
            shape.extend_from_slice(dims);
            Ok(Tensor::stack(&parts, 0)?.reshape(shape)?)
        };
        let map_stack = |get: fn(&MapTokens) -> &Tensor, dims: &[usize]| {
            stack(maps.iter().map(get).collect(), dims)
        };
        let traced = |get: fn(&MapTokens) -> Option<&Tensor>, dims: &[usize]| {
            let parts = maps
                .iter()
                .map(|m| {
                    get(m).ok_or_else(|| crate::Error::Internal("map features not kept".into()))
                })
                .collect::<Result<Vec<_>>>()?;
            stack(parts, dims)
        };
        let s = e * p / SEGMENT + c * q / SEGMENT + a;
        let masks = stack(fused.iter().map(|f| &f.1).collect(), &[s])?;
        let layer_stack = |l: usize| stack(fused.iter().map(|f| &f.2[l]).collect(), &[s, D_MODEL]);
        let fusion_input = || stack(fused.iter().map(|f| &f.0).collect(), &[s, D_MODEL]);
        if !trace {
            // `fuse` kept the last layer's output only (none without layers).
            let encodings = match self.agent2map_attn.is_empty() {
                true => fusion_input()?,
                false => layer_stack(0)?,
            };
            return Ok(EncoderOutput {
                agents,
                encodings,
                masks,
                trace: None,
            });
        }
        let agent2map_layers = (0..self.agent2map_attn.len())
            .map(layer_stack)
            .collect::<Result<Vec<_>>>()?;
        let fusion_input = fusion_input()?;
        let encodings = match agent2map_layers.last() {
            Some(last) => last.clone(),
            None => fusion_input.clone(),
        };
        Ok(EncoderOutput {
            agents,
            encodings,
            masks,
            trace: Some(EncoderTrace {
                agent_features,
                agent_cur_pos,
                agent_mask,
                agent2agent,
                lane_features: traced(|m| m.lane_features.as_ref(), &[e, p, D_MODEL])?,
                lane_cur_pos: map_stack(|m| &m.lane_cur_pos, &[e, D_MODEL])?,
                crosswalk_features: traced(|m| m.crosswalk_features.as_ref(), &[c, q, D_MODEL])?,
                crosswalk_cur_pos: map_stack(|m| &m.crosswalk_cur_pos, &[c, D_MODEL])?,
                fusion_input,
                agent2map_layers,
            }),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use candle_core::Device;

    /// The one-pass segment kernel against `segment_map` on the candle ops: the same tokens
    /// bit for bit and the same mask, with whole padding segments, partly padded segments,
    /// and a point whose x is not 0 but whose other columns are.
    #[test]
    fn segment_kernel_equals_the_candle_ops() -> Result<()> {
        let dev = Device::Cpu;
        let (e, p, f, d) = (3, 20, 5, 8);
        let mut map = vec![0f32; e * p * f];
        for point in 0..e * p {
            // Element 0 fully valid, element 1 valid in its first segment and one point of
            // its second, element 2 all padding.
            let (el, k) = (point / p, point % p);
            let valid = el == 0 || (el == 1 && (k < 10 || k == 13));
            if valid {
                map[point * f] = 1.0 + k as f32 * 0.5;
            }
        }
        let map = Tensor::from_vec(map, (e, p, f), &dev)?;
        let raw: Vec<f32> = (0..e * p * d)
            .map(|i| (i as f32 * 0.77).sin() * 3.0)
            .collect();
        let raw = Tensor::from_vec(raw, (e, p, d), &dev)?;
        let cur: Vec<f32> = (0..e * d).map(|i| (i as f32 * 1.3).cos()).collect();
        let cur = Tensor::from_vec(cur, (e, 1, d), &dev)?;
        let (fast, fast_mask) = segment_tokens(&map, &raw, &cur, Kernels::Required)?;
        let (slow, slow_mask) = segment_tokens(&map, &raw, &cur, Kernels::CandleOnly)?;
        let bits = |t: &Tensor| -> Result<Vec<u32>> {
            Ok(t.flatten_all()?
                .to_vec1::<f32>()?
                .iter()
                .map(|v| v.to_bits())
                .collect())
        };
        assert_eq!(fast.dims(), &[e * p / SEGMENT, d]);
        assert_eq!(bits(&fast)?, bits(&slow)?);
        assert_eq!(fast_mask.to_vec1::<f32>()?, vec![0., 0., 0., 0., 1., 1.]);
        assert_eq!(bits(&fast_mask)?, bits(&slow_mask)?);
        Ok(())
    }
}
