//! The replay: a bag's messages through a [`Node`] in log-time order, written back with the
//! node's answers and the Foxglove scene ([`replay`]).

use super::read::{BagReader, BagRecord, Channel, Schema};
use super::scene::{EgoBox, SCENE_TOPIC, Scene};
use super::write::{BagWriter, ROS2_PROFILE};
use crate::msg::{Message, Odometry, PredictedObjects, SceneUpdate, TrackedObjects};
use crate::node::{Cycle, EGO_ID, Node, Stats, class_of, seconds, to_map_velocity, yaw};
use jam::limits::{BAG_MAX_NODE_MESSAGES, BAG_MAX_REORDER_BYTES, MAX_ANIMATION_FRAMES};
use jam::scene::HdMap;
use jam::session::{Frame, Object};
use jam::sinks::render::motion::{ReplayBuilder, ReplayPrediction, Timeline};
use jam::{Error, Result};
use std::collections::{BTreeMap, HashMap};
use std::path::Path;
use std::sync::Arc;

pub use crate::node::{ODOMETRY_TOPIC, OUTPUT_TOPIC, TRACKED_TOPIC};

/// Most warnings a [`ReplaySummary`] keeps (all are counted).
pub const MAX_KEPT_WARNINGS: usize = 1000;

/// The name of rosbag2's metadata record (the bag's topics and counts, not copied: they would
/// be wrong for the output).
const ROSBAG2_METADATA: &str = "rosbag2";

/// What a replay reads and writes.
#[derive(Clone, Debug, PartialEq)]
pub struct ReplayOptions {
    /// The tracked objects' topic (`autoware_perception_msgs/msg/TrackedObjects`).
    pub tracked_topic: String,
    /// The ego's odometry topic (`nav_msgs/msg/Odometry`).
    pub odometry_topic: String,
    /// The topic of the predictions written (`autoware_perception_msgs/msg/PredictedObjects`).
    pub output_topic: String,
    /// The topic of the Foxglove scene (`foxglove_msgs/msg/SceneUpdate`) written.
    pub scene_topic: String,
    /// `Some(title)`: also build jam's replay viewer ([`ReplaySummary::timeline`]).
    pub timeline: Option<String>,
}

impl Default for ReplayOptions {
    /// Autoware's topics, the scene on [`SCENE_TOPIC`], no viewer.
    fn default() -> Self {
        ReplayOptions {
            tracked_topic: TRACKED_TOPIC.into(),
            odometry_topic: ODOMETRY_TOPIC.into(),
            output_topic: OUTPUT_TOPIC.into(),
            scene_topic: SCENE_TOPIC.into(),
            timeline: None,
        }
    }
}

/// What a replay did.
#[derive(Debug, Default)]
pub struct ReplaySummary {
    /// Messages of the input.
    pub messages: u64,
    /// Input messages written to the output unchanged.
    pub copied: u64,
    /// Input messages left out: those on the output and scene topics, which the replay's own
    /// replace.
    pub replaced: u64,
    /// Input metadata records left out (rosbag2's, whose topic list and counts the output
    /// would contradict) and attachments (not copied).
    pub records_left_out: u64,
    /// Tracked-objects messages answered (each a cycle, a prediction message and a scene
    /// update).
    pub cycles: u64,
    /// Odometry messages given to the node.
    pub odometry: u64,
    /// Input-topic messages that did not decode (each a warning; they are still copied).
    pub undecodable: u64,
    /// Every warning, up to [`MAX_KEPT_WARNINGS`]: messages that did not decode (naming the
    /// topic and log time), the node's, the viewer's.
    pub warnings: Vec<String>,
    /// How many warnings there were.
    pub warning_count: u64,
    /// The node's cycles.
    pub stats: Stats,
    /// jam's replay viewer of the cycles, when asked for ([`ReplayOptions::timeline`]).
    pub timeline: Option<Timeline>,
}

impl ReplaySummary {
    fn warn(&mut self, w: String) {
        self.warning_count += 1;
        if self.warnings.len() < MAX_KEPT_WARNINGS {
            self.warnings.push(w);
        }
    }
}

/// What an input message is to the node.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Kind {
    /// Odometry, before tracked objects of the same log time.
    Odometry,
    Tracked,
}

/// What the replay does with a channel's messages.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Role {
    Input(Kind),
    /// On the output topic: left out.
    Replaced,
}

/// One input-topic message, in file order.
#[derive(Clone, Copy, Debug)]
struct Entry {
    log_time: u64,
    kind: Kind,
    /// Whether the file has it after a message that comes later in log-time order (its bytes
    /// are then kept from the first pass).
    late: bool,
}

/// The first pass's findings.
struct Plan {
    schemas: Vec<Arc<Schema>>,
    channels: Vec<Arc<Channel>>,
    roles: BTreeMap<u16, Role>,
    /// Input-topic messages in file order.
    entries: Vec<Entry>,
    /// The bytes of the late entries, by file-order index.
    kept: HashMap<usize, Vec<u8>>,
    /// File-order indexes in log-time order (odometry first at equal times, then file order).
    order: Vec<usize>,
    /// Per file-order index, its place in `order`.
    place: Vec<usize>,
    /// The tracked channel's metadata (its QoS), given to the output channel.
    tracked_metadata: BTreeMap<String, String>,
}

fn format_error(path: &Path, message: String) -> Error {
    Error::Format {
        path: path.to_path_buf(),
        message,
    }
}

/// The role of `channel` (its schema `schema`), if any; a channel on an input topic with
/// another type or encoding is an error.
fn role(
    path: &Path,
    channel: &Channel,
    schema: Option<&Schema>,
    options: &ReplayOptions,
) -> Result<Option<Role>> {
    let (kind, expected) = if channel.topic == options.tracked_topic {
        (Kind::Tracked, TrackedObjects::NAME)
    } else if channel.topic == options.odometry_topic {
        (Kind::Odometry, Odometry::NAME)
    } else if channel.topic == options.output_topic || channel.topic == options.scene_topic {
        return Ok(Some(Role::Replaced));
    } else {
        return Ok(None);
    };
    if channel.message_encoding != "cdr" {
        return Err(format_error(
            path,
            format!(
                "topic `{}` (channel {}) has message encoding `{}`, not `cdr`",
                channel.topic, channel.id, channel.message_encoding
            ),
        ));
    }
    if let Some(schema) = schema
        && schema.name != expected
    {
        return Err(format_error(
            path,
            format!(
                "topic `{}` (channel {}) has type `{}`, not `{expected}`",
                channel.topic, channel.id, schema.name
            ),
        ));
    }
    Ok(Some(Role::Input(kind)))
}

/// The first pass: every record checked, the channels' roles, the input-topic messages
/// indexed and put in log-time order.
fn plan(input: &Path, options: &ReplayOptions) -> Result<Plan> {
    let mut reader = BagReader::open(input)?;
    let mut schemas = Vec::new();
    let mut channels = Vec::new();
    let mut roles = BTreeMap::new();
    let mut entries: Vec<Entry> = Vec::new();
    let mut kept = HashMap::new();
    let mut kept_bytes = 0u64;
    let mut latest: Option<(u64, Kind)> = None;
    let mut tracked_metadata = None;
    while let Some(record) = reader.next_record()? {
        match record {
            BagRecord::Schema(s) => schemas.push(s),
            BagRecord::Channel(c) => {
                let schema = reader.schemas().get(&c.schema_id).map(|s| &**s);
                if let Some(r) = role(input, &c, schema, options)? {
                    if r == Role::Input(Kind::Tracked) && tracked_metadata.is_none() {
                        tracked_metadata = Some(c.metadata.clone());
                    }
                    roles.insert(c.id, r);
                }
                channels.push(c);
            }
            BagRecord::Message(m) => {
                let Some(Role::Input(kind)) = roles.get(&m.channel.id).copied() else {
                    continue;
                };
                if entries.len() as u64 >= BAG_MAX_NODE_MESSAGES {
                    return Err(Error::Limit {
                        name: "BAG_MAX_NODE_MESSAGES",
                        what: "the messages on the tracked-objects and odometry topics".into(),
                        input: input.display().to_string(),
                        value: entries.len() as u64 + 1,
                        limit: BAG_MAX_NODE_MESSAGES,
                    });
                }
                let key = (m.log_time, kind);
                let late = latest.is_some_and(|l| key < l);
                if late {
                    kept_bytes += m.data.len() as u64;
                    if kept_bytes > BAG_MAX_REORDER_BYTES {
                        return Err(Error::Limit {
                            name: "BAG_MAX_REORDER_BYTES",
                            what: "the bytes of input messages out of log-time order".into(),
                            input: input.display().to_string(),
                            value: kept_bytes,
                            limit: BAG_MAX_REORDER_BYTES,
                        });
                    }
                    kept.insert(entries.len(), m.data);
                }
                latest = latest.max(Some(key));
                entries.push(Entry {
                    log_time: m.log_time,
                    kind,
                    late,
                });
            }
            _ => {}
        }
    }
    if !roles.values().any(|r| *r == Role::Input(Kind::Tracked)) {
        let topics: Vec<&str> = channels.iter().map(|c| c.topic.as_str()).collect();
        return Err(format_error(
            input,
            format!(
                "no channel on the tracked-objects topic `{}` (the bag's topics: {})",
                options.tracked_topic,
                if topics.is_empty() {
                    "none".into()
                } else {
                    topics.join(", ")
                }
            ),
        ));
    }
    let mut order: Vec<usize> = (0..entries.len()).collect();
    order.sort_by_key(|&i| (entries[i].log_time, entries[i].kind, i));
    let mut place = vec![0; entries.len()];
    for (p, &i) in order.iter().enumerate() {
        place[i] = p;
    }
    Ok(Plan {
        schemas,
        channels,
        roles,
        entries,
        kept,
        order,
        place,
        tracked_metadata: tracked_metadata.unwrap_or_default(),
    })
}

/// Replays the bag `input` through `node` and writes the bag `output`: every input channel and
/// message unchanged (same ids, schemas, metadata, sequence numbers, log and publish times;
/// input messages on the output topic left out, as the replay's own replace them; no
/// attachments, nor rosbag2's own metadata record), plus per tracked-objects message the
/// node's `PredictedObjects` on [`ReplayOptions::output_topic`] (CDR, schema `ros2msg`, the
/// tracked channel's metadata), and its `foxglove_msgs/msg/SceneUpdate` on
/// [`ReplayOptions::scene_topic`] (CDR, schema `ros2msg`, the same metadata; see [`Scene`]), both
/// logged and published at the input's log time. Input messages on the scene topic are left
/// out too. The one file is a rosbag2 bag that ROS 2 tools and rosbags read whole and that
/// Foxglove shows as it is, the scene in its 3D panel.
///
/// The node sees the odometry and tracked objects in log-time order (odometry first at equal
/// times, then file order), whatever the file's order. Two passes: the first checks the whole
/// file and indexes those messages (keeping the bytes of those the file has out of order), the
/// second copies and answers. A message that does not decode is a warning naming it (and is
/// still copied); a broken file, a channel of another type on an input topic, or a bag without
/// the tracked-objects topic is an error, and then no output is left behind. The output is
/// [`BagWriter`]'s: the same input gives the same bytes.
pub fn replay(
    input: &Path,
    output: &Path,
    node: &mut Node,
    map: &HdMap,
    options: &ReplayOptions,
) -> Result<ReplaySummary> {
    let topics = [
        &options.tracked_topic,
        &options.odometry_topic,
        &options.output_topic,
        &options.scene_topic,
    ];
    for (i, a) in topics.iter().enumerate() {
        if topics[..i].contains(a) {
            return Err(Error::Invalid(format!(
                "bag replay: topic `{a}` is given for two roles (tracked objects, odometry, \
                 output and scene must differ)"
            )));
        }
    }
    let same = |a: &Path, b: &Path| {
        matches!(
            (std::fs::canonicalize(a), std::fs::canonicalize(b)),
            (Ok(a), Ok(b)) if a == b
        )
    };
    if same(input, output) {
        return Err(Error::Invalid(format!(
            "bag replay: the output {} is the input",
            output.display()
        )));
    }
    let plan = plan(input, options)?;
    let result = write(input, output, node, map, options, &plan);
    if result.is_err() {
        let _ = std::fs::remove_file(output);
    }
    result
}

/// The second pass.
fn write(
    input: &Path,
    output: &Path,
    node: &mut Node,
    map: &HdMap,
    options: &ReplayOptions,
    plan: &Plan,
) -> Result<ReplaySummary> {
    let mut writer = BagWriter::create(output, ROS2_PROFILE)?;
    for s in &plan.schemas {
        writer.add_schema(s)?;
    }
    for c in &plan.channels {
        if plan.roles.get(&c.id) != Some(&Role::Replaced) {
            writer.add_channel(c)?;
        }
    }
    let mut channel = |name: &str, topic: &str| -> Result<u16> {
        let text = crate::msg::ros2msg_schema(name)
            .ok_or_else(|| Error::Internal(format!("no ros2msg schema text for {name}")))?;
        let schema = writer.new_schema(name, "ros2msg", text.as_bytes())?;
        writer.new_channel(schema, topic, "cdr", &plan.tracked_metadata)
    };
    let output_channel = channel(PredictedObjects::NAME, &options.output_topic)?;
    let scene_channel = channel(SceneUpdate::NAME, &options.scene_topic)?;

    let mut run = Run {
        input,
        node,
        options,
        plan,
        writer,
        output_channel,
        scene_channel,
        scene: Scene::new(map),
        sequence: 0,
        next: 0,
        ego: None,
        viewer: options
            .timeline
            .as_ref()
            .map(|title| Viewer::new(map, title)),
        summary: ReplaySummary::default(),
    };
    let mut reader = BagReader::open(input)?;
    let mut at = 0usize;
    let changed = || {
        format_error(
            input,
            "the file changed between the replay's two passes".into(),
        )
    };
    while let Some(record) = reader.next_record()? {
        match record {
            BagRecord::Message(m) => {
                run.summary.messages += 1;
                let role = plan.roles.get(&m.channel.id).copied();
                if role == Some(Role::Replaced) {
                    run.summary.replaced += 1;
                    continue;
                }
                run.writer.write(
                    m.channel.id,
                    m.sequence,
                    m.log_time,
                    m.publish_time,
                    &m.data,
                )?;
                run.summary.copied += 1;
                if let Some(Role::Input(kind)) = role {
                    let entry = plan.entries.get(at).ok_or_else(changed)?;
                    if (entry.log_time, entry.kind) != (m.log_time, kind) {
                        return Err(changed());
                    }
                    if !entry.late {
                        run.advance(plan.place[at] + 1, Some((at, &m.data)))?;
                    }
                    at += 1;
                }
            }
            BagRecord::Metadata(m) if m.name != ROSBAG2_METADATA => {
                run.writer.write_metadata(&m)?;
            }
            BagRecord::Metadata(_) | BagRecord::Attachment { .. } => {
                run.summary.records_left_out += 1;
            }
            BagRecord::Schema(_) | BagRecord::Channel(_) | BagRecord::Header { .. } => {}
        }
    }
    if at != plan.entries.len() {
        return Err(changed());
    }
    run.advance(plan.order.len(), None)?;
    let Run {
        writer,
        viewer,
        mut summary,
        ..
    } = run;
    writer.finish()?;
    if let Some(v) = viewer {
        summary.timeline = Some(v.builder.finish()?);
    }
    Ok(summary)
}

/// The second pass's state.
struct Run<'a> {
    input: &'a Path,
    node: &'a mut Node,
    options: &'a ReplayOptions,
    plan: &'a Plan,
    writer: BagWriter<std::io::BufWriter<std::fs::File>>,
    output_channel: u16,
    scene_channel: u16,
    scene: Scene,
    /// The sequence number of the next output message (and scene update).
    sequence: u32,
    /// The next place in log-time order to give the node.
    next: usize,
    /// The ego's latest odometry.
    ego: Option<Odometry>,
    viewer: Option<Viewer>,
    summary: ReplaySummary,
}

impl Run<'_> {
    /// Gives the node the input-topic messages of log-time places `next..end`; `current` is
    /// the file-order index and bytes of the message just read (the others are late, kept).
    fn advance(&mut self, end: usize, current: Option<(usize, &[u8])>) -> Result<()> {
        // A copy of the reference, so that `data` borrows the plan, not `self`.
        let plan = self.plan;
        while self.next < end {
            let at = plan.order[self.next];
            self.next += 1;
            let data = match current {
                Some((i, data)) if i == at => data,
                _ => plan.kept.get(&at).map(Vec::as_slice).ok_or_else(|| {
                    Error::Internal(format!(
                        "bag replay: input message {at} is needed before its place in the file \
                         but was not kept"
                    ))
                })?,
            };
            self.give(plan.entries[at], data)?;
        }
        Ok(())
    }

    /// One input-topic message to the node, and for tracked objects the outputs.
    fn give(&mut self, entry: Entry, data: &[u8]) -> Result<()> {
        let topic = match entry.kind {
            Kind::Odometry => &self.options.odometry_topic,
            Kind::Tracked => &self.options.tracked_topic,
        };
        let undecodable = |e: Error| {
            format!(
                "{}: the message logged at {} ns does not decode ({e}); left out of the replay",
                topic, entry.log_time
            )
        };
        match entry.kind {
            Kind::Odometry => match Odometry::from_cdr(data) {
                Ok(odometry) => {
                    self.summary.odometry += 1;
                    for w in self.node.on_odometry(&odometry) {
                        self.summary.warn(w);
                    }
                    self.ego = Some(odometry);
                }
                Err(e) => {
                    self.summary.undecodable += 1;
                    let w = undecodable(e);
                    self.summary.warn(w);
                }
            },
            Kind::Tracked => match TrackedObjects::from_cdr(data) {
                Ok(tracked) => {
                    let cycle = self.node.on_tracked(&tracked);
                    self.answer(entry.log_time, &cycle)?;
                }
                Err(e) => {
                    self.summary.undecodable += 1;
                    let w = undecodable(e);
                    self.summary.warn(w);
                }
            },
        }
        Ok(())
    }

    /// Writes a cycle's outputs at `log_time` and draws it.
    fn answer(&mut self, log_time: u64, cycle: &Cycle) -> Result<()> {
        let ego_box = self.node.options().ego_box;
        let ego = self.ego.as_ref().map(|o| EgoBox {
            pose: o.pose.pose,
            size: ego_box,
        });
        self.writer.write(
            self.output_channel,
            self.sequence,
            log_time,
            log_time,
            &cycle.output.to_cdr(),
        )?;
        let update = self.scene.update(cycle, ego.as_ref());
        self.writer.write(
            self.scene_channel,
            self.sequence,
            log_time,
            log_time,
            &update.to_cdr(),
        )?;
        self.sequence = self.sequence.wrapping_add(1);
        self.summary.cycles += 1;
        let latency = cycle.timing.node + cycle.timing.network + cycle.timing.output;
        self.summary.stats.record(cycle, latency);
        for w in &cycle.warnings {
            self.summary.warn(w.clone());
        }
        if let Some(viewer) = self.viewer.as_mut()
            && let Some(w) = viewer.push(cycle, self.ego.as_ref(), ego_box)
        {
            let w = format!("{}: {w}", self.input.display());
            self.summary.warn(w);
        }
        Ok(())
    }
}

/// jam's replay viewer, fed cycle by cycle.
struct Viewer {
    builder: ReplayBuilder,
    frames: u64,
    last_time: Option<f64>,
    full: bool,
}

impl Viewer {
    fn new(map: &HdMap, title: &str) -> Viewer {
        Viewer {
            builder: ReplayBuilder::new(map.clone(), Some(title.to_string())),
            frames: 0,
            last_time: None,
            full: false,
        }
    }

    /// Adds a cycle's frame and predictions; a warning when it cannot.
    fn push(&mut self, cycle: &Cycle, ego: Option<&Odometry>, ego_box: [f32; 3]) -> Option<String> {
        let stamp = cycle.output.header.stamp;
        let time = seconds(&stamp);
        if self.full {
            return None;
        }
        if self.frames >= MAX_ANIMATION_FRAMES {
            self.full = true;
            return Some(format!(
                "the viewer holds the first {MAX_ANIMATION_FRAMES} cycles \
                 (jam::limits::MAX_ANIMATION_FRAMES); the later ones are not drawn"
            ));
        }
        if self.last_time.is_some_and(|t| time <= t) {
            return Some(format!(
                "the cycle of stamp {}.{:09} s does not come after the previous one; not drawn",
                stamp.sec, stamp.nanosec
            ));
        }
        let frame = frame_of(cycle, ego, ego_box, time);
        let shown = match &cycle.prediction {
            Some(p) => match ReplayPrediction::of_frame(&frame, &p.pairs) {
                Ok((shown, _)) => shown,
                Err(e) => return Some(format!("the cycle at {time:.3} s is not drawn: {e}")),
            },
            None => Vec::new(),
        };
        match self.builder.push(&frame, shown) {
            Ok(()) => {
                self.frames += 1;
                self.last_time = Some(time);
                None
            }
            Err(e) => Some(format!("the cycle at {time:.3} s is not drawn: {e}")),
        }
    }
}

/// An object of the viewer's frame: the pose, heading, velocity (the message's twist is in
/// the object's own frame, turned here into the map's) and box; `None` where not finite.
fn object(
    id: i64,
    object_type: i32,
    pose: &crate::msg::Pose,
    twist: &crate::msg::Twist,
    size: [f64; 3],
) -> Option<Object> {
    let heading = yaw(&pose.orientation)?;
    let (vx, vy) = to_map_velocity(heading, twist.linear.x, twist.linear.y);
    let o = Object {
        id,
        object_type,
        x: pose.position.x,
        y: pose.position.y,
        z: pose.position.z,
        heading: heading as f32,
        vx: vx as f32,
        vy: vy as f32,
        length: size[0] as f32,
        width: size[1] as f32,
        height: size[2] as f32,
    };
    let finite = [o.x, o.y, o.z].iter().all(|v| v.is_finite())
        && [o.vx, o.vy, o.length, o.width, o.height]
            .iter()
            .all(|v| v.is_finite() && (v.abs() < 1e6));
    finite.then_some(o)
}

/// The viewer's frame of a cycle: its objects under the node's track ids, and the ego (from
/// its latest odometry) as [`EGO_ID`].
fn frame_of(cycle: &Cycle, ego: Option<&Odometry>, ego_box: [f32; 3], time: f64) -> Frame {
    let mut objects: Vec<Object> = Vec::new();
    for (o, &id) in cycle.output.objects.iter().zip(&cycle.track_ids) {
        if objects.iter().any(|p| p.id == id) {
            continue;
        }
        let d = &o.shape.dimensions;
        let size = match o.shape.type_ {
            crate::msg::Shape::CYLINDER => [d.x, d.x, d.z],
            _ => [d.x, d.y, d.z],
        };
        let k = &o.kinematics;
        objects.extend(object(
            id,
            class_of(&o.classification),
            &k.initial_pose_with_covariance.pose,
            &k.initial_twist_with_covariance.twist,
            size,
        ));
    }
    if let Some(ego) = ego {
        objects.extend(object(
            EGO_ID,
            jam::scene::input::object_type::VEHICLE,
            &ego.pose.pose,
            &ego.twist.twist,
            ego_box.map(f64::from),
        ));
    }
    Frame {
        time,
        objects,
        signals: Vec::new(),
    }
}
