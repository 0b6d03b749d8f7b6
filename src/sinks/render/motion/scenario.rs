//! [`Timeline::from_scenario`] and [`Timeline::from_scene`]: one pair's prediction played over
//! the scenario's (or the scene's) time.

use super::{
    AgentPose, PredictionSource, STEP_SECONDS, ShownPrediction, Timeline, TimelineFrame,
    TimelinePrediction, TimelineTrack,
};
use crate::error::{Error, Result};
use crate::modes::JointModes;
use crate::scene::input::{ScenarioInput, TrackState};
use crate::scene::{FUTURE, HISTORY, NEIGHBORS, STATE_DIM, Scene};
use crate::sinks::render::MAP_RADIUS;
use crate::sinks::render::from_scenario::Frame;
use crate::sinks::render::input::{AgentKind, AgentRole, RenderInput, SignalMark, SignalState};
use glam::Vec2;

impl Timeline {
    /// The pair `scene` of `scenario` over the scenario's time, one frame per step (10 Hz): the
    /// history plays up to the current step, then the prediction (when given) unrolls step by
    /// step while every other agent and the signals move with their logged states; the two
    /// target agents' logged future is the ground truth.
    ///
    /// The requirements on `scene` and `prediction` are those of [`RenderInput::from_scenario`]
    /// (the picture frame is the scene frame). Without a prediction the frames after the
    /// current step show the ground truth alone.
    pub fn from_scenario(
        scenario: &ScenarioInput,
        scene: &Scene,
        prediction: Option<&JointModes>,
    ) -> Result<Timeline> {
        let still = RenderInput::from_scenario(scenario, scene, prediction)?;
        // `from_scenario` has checked the pose and the track ids.
        let (Some(pose), Some(track_ids)) = (scene.meta.pose, scene.meta.track_ids) else {
            return Err(Error::Invalid("the scene has no pose or track ids".into()));
        };
        let current = scenario.current_time_index;
        let steps = scenario
            .tracks
            .iter()
            .map(|t| t.states.len())
            .max()
            .unwrap_or(0)
            .max(current + 1);
        if steps as u64 > crate::limits::MAX_ANIMATION_FRAMES {
            return Err(super::too_many_frames(
                &format!("scenario {}", scenario.scenario_id),
                steps,
            ));
        }
        let frame = Frame::new(pose, current);
        let focus = still.focus();
        let near = |p: Vec2| p.distance(focus) <= MAP_RADIUS;
        let pose_of = |s: &TrackState| AgentPose {
            position: frame.point(s.x, s.y),
            heading: frame.heading(s.heading),
            length: s.length,
            width: s.width,
            speed: s.vx.hypot(s.vy),
            observed: true,
        };

        let mut tracks: Vec<TimelineTrack> = scenario
            .tracks
            .iter()
            .filter_map(|track| {
                let role = match track.id {
                    id if id == track_ids[0] => AgentRole::Target0,
                    id if id == track_ids[1] => AgentRole::Target1,
                    _ => AgentRole::Other,
                };
                let states: Vec<Option<AgentPose>> = (0..steps)
                    .map(|t| track.states.get(t).filter(|s| s.valid).map(pose_of))
                    .collect();
                let shown =
                    role != AgentRole::Other || states.iter().flatten().any(|s| near(s.position));
                shown.then(|| TimelineTrack {
                    id: Some(track.id),
                    kind: AgentKind::from_type(track.object_type),
                    role,
                    states,
                })
            })
            .collect();
        tracks.sort_by_key(|t| role_order(t.role));

        let origin_of = |t: usize, mode_start: Option<Vec2>| {
            tracks[t].states[current]
                .map(|s| s.position)
                .or(mode_start)
                .unwrap_or(Vec2::ZERO)
        };
        let first_point = |a: usize| {
            still
                .modes
                .first()
                .and_then(|m| m.trajectories[a].first().copied())
        };
        let prediction = TimelinePrediction {
            tracks: [0, 1],
            issued: current,
            origin: [origin_of(0, first_point(0)), origin_of(1, first_point(1))],
            source: PredictionSource::Network,
            modes: still.modes,
            ground_truth: still.ground_truth,
        };

        let frames = (0..steps)
            .map(|t| TimelineFrame {
                time: t as f64 * STEP_SECONDS,
                signals: scenario
                    .traffic_signals
                    .get(t)
                    .into_iter()
                    .flatten()
                    .map(|s| SignalMark {
                        position: frame.point(s.stop_point.x, s.stop_point.y),
                        state: SignalState::from_womd(s.state),
                    })
                    .filter(|s| near(s.position))
                    .collect(),
                predictions: shown_from(current, t),
            })
            .collect();
        let mut map = still.map;
        map.signals.clear();
        let timeline = Timeline {
            title: still.title,
            map,
            frames,
            tracks,
            predictions: vec![prediction],
            focus,
        };
        timeline.validate()?;
        Ok(timeline)
    }

    /// `scene` over its own time: its 11 history steps (1.1 s), then the prediction (when
    /// given) unrolling over the 80 future steps. A scene logs nothing after the current step,
    /// so from then on every agent is drawn faded where it was last seen; the map and the
    /// signal states are the scene's own (as at the current step, in every frame); the ground
    /// truth is drawn when the scene's metadata has it.
    pub fn from_scene(scene: &Scene, prediction: Option<&JointModes>) -> Timeline {
        let still = RenderInput::from_scene(scene, prediction);
        let focus = still.focus();
        let current = HISTORY - 1;
        let steps = HISTORY + FUTURE;
        let ids = scene.meta.track_ids;
        let mut tracks = Vec::new();
        for a in 0..=NEIGHBORS {
            let Some(rows) = scene.agent_history(a) else {
                continue;
            };
            let row = |t: usize| &rows[t * STATE_DIM..(t + 1) * STATE_DIM];
            let mut states: Vec<Option<AgentPose>> = (0..HISTORY)
                .map(|t| {
                    let r = row(t);
                    (r.iter().sum::<f32>() != 0.0).then(|| AgentPose {
                        position: Vec2::new(r[0], r[1]),
                        heading: r[2],
                        length: r[5],
                        width: r[6],
                        speed: r[3].hypot(r[4]),
                        observed: true,
                    })
                })
                .collect();
            // Padding: no state at the current step.
            let Some(last) = states[current] else {
                continue;
            };
            let seen = AgentPose {
                observed: false,
                ..last
            };
            states.extend(std::iter::repeat_n(Some(seen), steps - HISTORY));
            let role = match a {
                0 => AgentRole::Target0,
                1 => AgentRole::Target1,
                _ => AgentRole::Other,
            };
            tracks.push(TimelineTrack {
                id: ids.filter(|_| a < 2).map(|ids| ids[a]),
                kind: AgentKind::from_type(row(current)[8].trunc() as i32),
                role,
                states,
            });
        }
        let target = |a: usize| tracks.iter().position(|t| role_order(t.role) == a);
        let origin = |a: usize| {
            target(a)
                .and_then(|t| tracks[t].states[current])
                .map(|s| s.position)
                .unwrap_or(Vec2::ZERO)
        };
        // A scene always has both target agents (validated on construction).
        let pair = [target(0).unwrap_or(0), target(1).unwrap_or(0)];
        let prediction = TimelinePrediction {
            tracks: pair,
            issued: current,
            origin: [origin(0), origin(1)],
            source: PredictionSource::Network,
            modes: still.modes,
            ground_truth: still.ground_truth,
        };
        let has_pair = tracks.len() >= 2;
        let frames = (0..steps)
            .map(|t| TimelineFrame {
                time: t as f64 * STEP_SECONDS,
                signals: still.map.signals.clone(),
                predictions: if has_pair {
                    shown_from(current, t)
                } else {
                    Vec::new()
                },
            })
            .collect();
        let mut map = still.map;
        map.signals.clear();
        Timeline {
            title: still.title,
            map,
            frames,
            predictions: if has_pair {
                vec![prediction]
            } else {
                Vec::new()
            },
            tracks,
            focus,
        }
    }
}

fn role_order(role: AgentRole) -> usize {
    match role {
        AgentRole::Target0 => 0,
        AgentRole::Target1 => 1,
        AgentRole::Other => 2,
    }
}

/// The one prediction (index 0) a frame at step `t` shows: from the current step on, with the
/// steps elapsed since it; none before.
fn shown_from(current: usize, t: usize) -> Vec<ShownPrediction> {
    (t >= current)
        .then(|| ShownPrediction {
            prediction: 0,
            elapsed: t - current,
        })
        .into_iter()
        .collect()
}
