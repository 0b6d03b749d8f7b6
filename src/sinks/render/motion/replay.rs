//! [`ReplayBuilder`]: a [`Timeline`] filled frame by frame with what a stack observed and
//! predicted (a session replay).

use super::{
    AgentPose, PredictionSource, STEP_SECONDS, ShownPrediction, Timeline, TimelineFrame,
    TimelinePrediction, TimelineTrack,
};
use crate::error::{Error, Result};
use crate::modes::JointModes;
use crate::scene::{HdMap, Pose};
use crate::session::{Frame, PairOutcome, PairResult};
use crate::sinks::render::from_scenario::{Frame as PictureFrame, map_from_scenario};
use crate::sinks::render::input::{
    AgentKind, AgentRole, MapLayer, RenderMode, SignalMark, SignalState,
};
use glam::Vec2;
use std::collections::HashMap;

/// Map features further than this (m) outside the box of everything observed are left out.
const MAP_MARGIN: f32 = 60.0;

/// A pair that [`ReplayPrediction::of_frame`] cannot place in its frame, with the id of its
/// agent that is not an object of the frame.
pub type Unplaced<'a> = (&'a PairResult, i64);

/// One pair's prediction at one frame of a replay, in the map's frame.
#[derive(Clone, Debug, PartialEq)]
pub struct ReplayPrediction {
    /// The track ids of the pair (agent 0, agent 1), as in the frame's objects.
    pub track_ids: [i64; 2],
    /// The modes, most probable first.
    pub modes: Vec<ReplayMode>,
    /// `Some(reason)`: a constant-velocity fallback, not the network's output (drawn dashed
    /// grey, the reason in the legend).
    pub fallback: Option<String>,
}

/// One mode of a [`ReplayPrediction`].
#[derive(Clone, Debug, PartialEq)]
pub struct ReplayMode {
    /// Its probability.
    pub probability: f32,
    /// Per agent, the future positions (x, y in the map's frame, m) at 10 Hz, the first 0.1 s
    /// after the frame.
    pub trajectories: [Vec<[f64; 2]>; 2],
}

impl ReplayPrediction {
    /// What a session returned for one pair, as a replay draws it: the network's joint modes
    /// ([`ReplayPrediction::network`]) or the fallback's constant-velocity points with its
    /// reason ([`ReplayPrediction::fallback`]).
    pub fn from_pair(pair: &PairResult) -> Result<ReplayPrediction> {
        match &pair.outcome {
            PairOutcome::Predicted(modes) => ReplayPrediction::network(pair.track_ids, modes),
            PairOutcome::Fallback { reason, agents } => {
                let xy = |a: usize| {
                    agents[a]
                        .iter()
                        .map(|q| [f64::from(q.x), f64::from(q.y)])
                        .collect()
                };
                Ok(ReplayPrediction::fallback(
                    pair.track_ids,
                    [xy(0), xy(1)],
                    reason.to_string(),
                ))
            }
        }
    }

    /// A session frame's `pairs` as [`ReplayBuilder::push`] takes them for `frame`, and apart
    /// the pairs it cannot place: those with an agent that is not an object of the frame (held
    /// but not observed now, a `no_current_state` fallback), each with that agent's id.
    pub fn of_frame<'a>(
        frame: &Frame,
        pairs: &'a [PairResult],
    ) -> Result<(Vec<ReplayPrediction>, Vec<Unplaced<'a>>)> {
        let mut shown = Vec::new();
        let mut left_out = Vec::new();
        for pair in pairs {
            let absent = pair
                .track_ids
                .into_iter()
                .find(|id| frame.objects.iter().all(|o| o.id != *id));
            match absent {
                Some(id) => left_out.push((pair, id)),
                None => shown.push(ReplayPrediction::from_pair(pair)?),
            }
        }
        Ok((shown, left_out))
    }

    /// The network's joint modes for the pair `track_ids`, from their global-frame
    /// trajectories (the scene must have had a pose, as a session's scenes do).
    pub fn network(track_ids: [i64; 2], modes: &JointModes) -> Result<ReplayPrediction> {
        let modes = modes
            .modes
            .iter()
            .map(|mode| {
                let trajectory = |a: usize| {
                    mode.agents[a]
                        .global
                        .as_ref()
                        .map(|g| g.iter().map(|p| [f64::from(p.x), f64::from(p.y)]).collect())
                        .ok_or_else(|| {
                            Error::Invalid(format!(
                                "the prediction for tracks {track_ids:?} has no global-frame \
                                 trajectories (its scene had no pose)"
                            ))
                        })
                };
                Ok(ReplayMode {
                    probability: mode.probability,
                    trajectories: [trajectory(0)?, trajectory(1)?],
                })
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(ReplayPrediction {
            track_ids,
            modes,
            fallback: None,
        })
    }

    /// A fallback for the pair `track_ids`: one trajectory per agent (map frame, 10 Hz from
    /// 0.1 s after the frame), with the reason the network was not used.
    pub fn fallback(
        track_ids: [i64; 2],
        trajectories: [Vec<[f64; 2]>; 2],
        reason: impl Into<String>,
    ) -> ReplayPrediction {
        ReplayPrediction {
            track_ids,
            modes: vec![ReplayMode {
                probability: 1.0,
                trajectories,
            }],
            fallback: Some(reason.into()),
        }
    }
}

/// Builds a replay's [`Timeline`]: [`ReplayBuilder::push`] each frame (objects, signals and the
/// predictions made at it), then [`ReplayBuilder::finish`].
///
/// The picture frame has the map's axes (north up for a WOMD map), its origin at the first
/// predicted pair's midpoint (the first frame's objects' centroid when nothing is predicted),
/// which is also where the view centres. A pair's prediction is shown from the frame it was
/// made at until a newer one for the pair replaces it or its horizon has passed, unrolling with
/// the time elapsed; the pair's positions in the later frames are its ground truth. Tracks in a
/// predicted pair are drawn as target agents (the first of the pair in agent 0's colour).
///
/// ```no_run
/// use jam::sinks::render::motion::{ReplayBuilder, ReplayPrediction};
/// # fn frames() -> Vec<(jam::session::Frame, Vec<ReplayPrediction>)> { Vec::new() }
/// # let map = jam::scene::HdMap::default();
/// let mut replay = ReplayBuilder::new(map, Some("replay".into()));
/// for (frame, predictions) in frames() {
///     replay.push(&frame, predictions)?;
/// }
/// let timeline = replay.finish()?;
/// # Ok::<(), jam::Error>(())
/// ```
#[derive(Debug)]
pub struct ReplayBuilder {
    title: Option<String>,
    map: HdMap,
    frames: Vec<(Frame, Vec<ReplayPrediction>)>,
}

impl ReplayBuilder {
    /// A replay over `map` (its lanes, road lines and edges, crosswalks and stop signs).
    pub fn new(map: HdMap, title: Option<String>) -> ReplayBuilder {
        ReplayBuilder {
            title,
            map,
            frames: Vec::new(),
        }
    }

    /// Adds the next frame and the predictions made at it. The frame's time must come after
    /// the previous one's, its values be finite and each object id appear once; every
    /// prediction must name two objects of the frame, with finite points.
    pub fn push(&mut self, frame: &Frame, predictions: Vec<ReplayPrediction>) -> Result<()> {
        let at = self.frames.len();
        if at as u64 >= crate::limits::MAX_ANIMATION_FRAMES {
            return Err(super::too_many_frames("the replay", at + 1));
        }
        if !frame.time.is_finite() {
            return Err(Error::Invalid(format!(
                "replay frame {at}: time is not finite"
            )));
        }
        if let Some((last, _)) = self.frames.last()
            && frame.time.partial_cmp(&last.time) != Some(std::cmp::Ordering::Greater)
        {
            return Err(Error::Invalid(format!(
                "replay frame {at}: time {} does not come after {}",
                frame.time, last.time
            )));
        }
        let mut ids = HashMap::new();
        for o in &frame.objects {
            let finite = [o.x, o.y].iter().all(|v| v.is_finite())
                && [o.heading, o.vx, o.vy, o.length, o.width]
                    .iter()
                    .all(|v| v.is_finite());
            if !finite {
                return Err(Error::Invalid(format!(
                    "replay frame {at}: object {} has a non-finite value",
                    o.id
                )));
            }
            if ids.insert(o.id, ()).is_some() {
                return Err(Error::Invalid(format!(
                    "replay frame {at}: object id {} appears twice",
                    o.id
                )));
            }
        }
        for p in &predictions {
            if p.track_ids[0] == p.track_ids[1]
                || p.track_ids.iter().any(|id| !ids.contains_key(id))
            {
                return Err(Error::Invalid(format!(
                    "replay frame {at}: the prediction for tracks {:?} does not name two objects \
                     of the frame",
                    p.track_ids
                )));
            }
            let finite = p.modes.iter().all(|m| {
                m.probability.is_finite()
                    && m.trajectories
                        .iter()
                        .flatten()
                        .flatten()
                        .all(|v| v.is_finite())
            });
            if !finite {
                return Err(Error::Invalid(format!(
                    "replay frame {at}: the prediction for tracks {:?} has a non-finite value",
                    p.track_ids
                )));
            }
        }
        self.frames.push((frame.clone(), predictions));
        Ok(())
    }

    /// The timeline of every frame pushed (at least one).
    pub fn finish(self) -> Result<Timeline> {
        let Some(pose) = anchor(&self.frames) else {
            return Err(Error::Invalid("the replay has no frames".into()));
        };
        let picture = PictureFrame::new(pose, 0);
        let (tracks, index) = tracks_of(&self.frames, &picture);
        let (predictions, frames) = predictions_and_frames(&self.frames, &picture, &tracks, &index);
        let map = map_near(self.map, &tracks, &picture);
        let timeline = Timeline {
            title: self.title,
            map,
            frames,
            tracks,
            predictions,
            focus: Vec2::ZERO,
        };
        timeline.validate()?;
        Ok(timeline)
    }
}

/// The picture frame's origin (see [`ReplayBuilder`]): the first predicted pair's midpoint,
/// else the first frame's objects' centroid; `None` without frames.
fn anchor(frames: &[(Frame, Vec<ReplayPrediction>)]) -> Option<Pose> {
    let (first, _) = frames.first()?;
    let anchor = frames
        .iter()
        .find_map(|(frame, predictions)| {
            let p = predictions.first()?;
            let at = |id: i64| frame.objects.iter().find(|o| o.id == id);
            let (a, b) = (at(p.track_ids[0])?, at(p.track_ids[1])?);
            Some(((a.x + b.x) / 2.0, (a.y + b.y) / 2.0))
        })
        .unwrap_or_else(|| {
            let n = first.objects.len().max(1) as f64;
            let sum = first
                .objects
                .iter()
                .fold((0.0, 0.0), |(x, y), o| (x + o.x, y + o.y));
            (sum.0 / n, sum.1 / n)
        });
    Some(Pose {
        x: anchor.0,
        y: anchor.1,
        heading: 0.0,
    })
}

/// Every track, in order of first appearance, with its state in each frame and its role from
/// the predicted pairs; and the index of each object id among them.
fn tracks_of(
    frames: &[(Frame, Vec<ReplayPrediction>)],
    picture: &PictureFrame,
) -> (Vec<TimelineTrack>, HashMap<i64, usize>) {
    let n = frames.len();
    let mut index: HashMap<i64, usize> = HashMap::new();
    let mut tracks: Vec<TimelineTrack> = Vec::new();
    for (f, (frame, predictions)) in frames.iter().enumerate() {
        for o in &frame.objects {
            let t = *index.entry(o.id).or_insert_with(|| {
                tracks.push(TimelineTrack {
                    id: Some(o.id),
                    kind: AgentKind::from_type(o.object_type),
                    role: AgentRole::Other,
                    states: vec![None; n],
                });
                tracks.len() - 1
            });
            tracks[t].states[f] = Some(AgentPose {
                position: picture.point(o.x, o.y),
                heading: o.heading,
                length: o.length,
                width: o.width,
                speed: o.vx.hypot(o.vy),
                observed: true,
            });
        }
        for p in predictions {
            for (a, role) in [(0, AgentRole::Target0), (1, AgentRole::Target1)] {
                let track = &mut tracks[index[&p.track_ids[a]]];
                if track.role == AgentRole::Other {
                    track.role = role;
                }
            }
        }
    }
    (tracks, index)
}

/// Every prediction, and each frame with the predictions it shows: a pair's latest, until its
/// horizon has passed.
fn predictions_and_frames(
    frames: &[(Frame, Vec<ReplayPrediction>)],
    picture: &PictureFrame,
    tracks: &[TimelineTrack],
    index: &HashMap<i64, usize>,
) -> (Vec<TimelinePrediction>, Vec<TimelineFrame>) {
    let mut predictions = Vec::new();
    let mut latest: HashMap<[i64; 2], usize> = HashMap::new();
    let mut shown_frames = Vec::with_capacity(frames.len());
    for (f, (frame, made)) in frames.iter().enumerate() {
        for p in made {
            predictions.push(timeline_prediction(frames, f, p, picture, tracks, index));
            latest.insert(p.track_ids, predictions.len() - 1);
        }
        shown_frames.push(TimelineFrame {
            time: frame.time,
            signals: frame
                .signals
                .iter()
                .map(|s| SignalMark {
                    position: picture.point(s.stop_point.x, s.stop_point.y),
                    state: SignalState::from_womd(s.state),
                })
                .collect(),
            predictions: shown_at(frames, frame.time, &latest, &predictions),
        });
    }
    (predictions, shown_frames)
}

/// The prediction `p` made at frame `f`, in the picture frame, with the pair's observed
/// positions over its horizon after `f` as its ground truth.
fn timeline_prediction(
    frames: &[(Frame, Vec<ReplayPrediction>)],
    f: usize,
    p: &ReplayPrediction,
    picture: &PictureFrame,
    tracks: &[TimelineTrack],
    index: &HashMap<i64, usize>,
) -> TimelinePrediction {
    let time = frames[f].0.time;
    let pair = p.track_ids.map(|id| index[&id]);
    let origin = pair.map(|t| tracks[t].states[f].map(|s| s.position).unwrap_or_default());
    let horizon = horizon(
        p.modes
            .iter()
            .flat_map(|m| m.trajectories.iter().map(Vec::len)),
    );
    let ground_truth = pair.map(|t| {
        (f + 1..frames.len())
            .take_while(|&g| frames[g].0.time - time <= horizon as f64 * STEP_SECONDS + 1e-6)
            .filter_map(|g| tracks[t].states[g].map(|s| s.position))
            .collect()
    });
    TimelinePrediction {
        tracks: pair,
        issued: f,
        origin,
        source: match &p.fallback {
            Some(reason) => PredictionSource::Fallback(reason.clone()),
            None => PredictionSource::Network,
        },
        modes: p
            .modes
            .iter()
            .map(|m| RenderMode {
                probability: m.probability,
                trajectories: m
                    .trajectories
                    .each_ref()
                    .map(|t| t.iter().map(|q| picture.point(q[0], q[1])).collect()),
            })
            .collect(),
        ground_truth,
    }
}

/// The latest prediction of each pair whose horizon has not passed at `time`, in the order
/// they were made, with the steps elapsed since.
fn shown_at(
    frames: &[(Frame, Vec<ReplayPrediction>)],
    time: f64,
    latest: &HashMap<[i64; 2], usize>,
    predictions: &[TimelinePrediction],
) -> Vec<ShownPrediction> {
    let mut shown: Vec<ShownPrediction> = latest
        .values()
        .filter_map(|&i| {
            let p = &predictions[i];
            let issued_at = frames[p.issued].0.time;
            let elapsed = ((time - issued_at) / STEP_SECONDS).round() as usize;
            let horizon = horizon(
                p.modes
                    .iter()
                    .flat_map(|m| m.trajectories.iter().map(Vec::len)),
            );
            (elapsed <= horizon).then_some(ShownPrediction {
                prediction: i,
                elapsed,
            })
        })
        .collect();
    shown.sort_by_key(|s| s.prediction);
    shown
}

/// The longest of the trajectory lengths `lengths` (steps), 0 for none.
fn horizon(lengths: impl Iterator<Item = usize>) -> usize {
    lengths.max().unwrap_or(0)
}

/// The map's features within [`MAP_MARGIN`] of the box of everything observed, without
/// signals (each frame has its own).
fn map_near(map: HdMap, tracks: &[TimelineTrack], picture: &PictureFrame) -> MapLayer {
    let (lo, hi) = tracks.iter().flat_map(|t| t.states.iter().flatten()).fold(
        (Vec2::splat(f32::INFINITY), Vec2::splat(f32::NEG_INFINITY)),
        |(lo, hi), s| (lo.min(s.position), hi.max(s.position)),
    );
    let (lo, hi) = if lo.x <= hi.x {
        (lo - MAP_MARGIN, hi + MAP_MARGIN)
    } else {
        (Vec2::splat(-MAP_MARGIN), Vec2::splat(MAP_MARGIN))
    };
    let near = |p: Vec2| p.cmpge(lo).all() && p.cmple(hi).all();
    let scenario = map.into_scenario("replay");
    let mut layer = map_from_scenario(&scenario, picture, &near);
    layer.signals.clear();
    layer
}
