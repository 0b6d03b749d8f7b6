//! The live node on DDS (RTPS, with [`rustdds`]): Autoware's topics in, the predictions out.
//!
//! # Topics and types
//!
//! ROS 2 topic `/a/b` is DDS topic `rt/a/b` ([`dds_topic`]) and type `pkg/msg/Name` is
//! `pkg::msg::dds_::Name_` ([`dds_type`]), as ROS 2's DDS middlewares map them, so a ROS 2
//! node (or any DDS application using those names) talks to this one. Payloads are our own CDR
//! codec's ([`Message`]): rustdds moves bytes ([`CdrBytes`]) and never (de)serializes a type.
//!
//! # QoS
//!
//! Autoware's for the prediction stage, on both subscriptions and the publisher: reliable,
//! volatile, keep-last with depth 1 ([`autoware_qos`]).
//!
//! # Threads and the loop
//!
//! - rustdds's own threads (its event loop and discovery) receive and send;
//! - a *reader* thread waits on both readers (a `mio` poll) and, each time it wakes, takes
//!   every odometry sample first, then every tracked-objects sample, decodes them and hands
//!   them over in that order, each with the instant it was taken (its *receipt*), so that no
//!   odometry sample is lost while a cycle runs;
//! - the *node* thread (the caller of [`DdsNode::run`]) owns the [`Node`] and the writer. It
//!   waits for the reader thread; then it drains everything handed over: every odometry sample
//!   goes to [`Node::on_odometry`], in order, and of the tracked-objects messages only the
//!   newest is answered (the others are *superseded*, counted, and dropped): a cycle never
//!   queues behind the previous one. The cycle's output is published; the cycle's latency is
//!   receipt to publish.
//!
//! Undecodable messages are a warning on stderr naming the topic; the node goes on. A cycle's
//! warnings go to stderr prefixed by the input's stamp. Every `report_every` the node prints
//! [`Stats::summary`] on stderr, and a last one when it stops: on the stop flag (the command
//! sets it on SIGINT / SIGTERM) or after `max_cycles` answered cycles.
//!
//! # `localhost`
//!
//! With [`DdsOptions::localhost`] the participant is built with rustdds's
//! `with_only_networks([127.0.0.1])` and `same_host_loopback(true)`, which means, exactly:
//! - multicast (SPDP discovery and user traffic, group 239.255.0.1) is joined and sent only on
//!   the interface 127.0.0.1 (none at all where `lo` has no MULTICAST flag, Linux's default);
//! - the unicast locators advertised in discovery are 127.0.0.1 only;
//! - SPDP announcements also go to 127.0.0.1 at the well-known unicast discovery ports of
//!   participant ids 0..12 of the domain, so same-host peers discover each other without
//!   multicast; a peer seen sending from a loopback address is then reached on its loopback
//!   locator.
//!
//! It is not a firewall: rustdds binds its unicast receive sockets to 0.0.0.0 and sends
//! unicast to the locators peers advertise; a peer that learns of this participant and
//! advertises another address would be answered there. Peers on this host configured for
//! loopback (as the tests' peer is) never cause that.

use crate::msg::{Message, Odometry, PredictedObjects, Time, TrackedObjects, dds_topic, dds_type};
use crate::node::{Node, Stats};
use jam::{Error, Result};
use rustdds::mio1::{Events, Interest, Poll, Token};
use rustdds::no_key::{
    DataReader, DataWriter, Decode, DefaultDecoder, DeserializerAdapter, SerializerAdapter,
};
use rustdds::{
    DomainParticipant, DomainParticipantBuilder, QosPolicies, QosPolicyBuilder, ReadCondition,
    RepresentationIdentifier, TopicKind, policy,
};
use std::net::{IpAddr, Ipv4Addr};
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc;
use std::time::{Duration, Instant};

pub use crate::node::{ODOMETRY_TOPIC, OUTPUT_TOPIC, TRACKED_TOPIC};

/// How often the loops look at the stop flag while idle.
const IDLE_TICK: Duration = Duration::from_millis(100);

/// How long the node waits, when it stops, for subscribers to acknowledge its last output.
const FLUSH_WAIT: Duration = Duration::from_secs(2);

/// How a [`DdsNode`] joins DDS.
#[derive(Clone, Debug, PartialEq)]
pub struct DdsOptions {
    /// The DDS domain (ROS 2's `ROS_DOMAIN_ID`).
    pub domain: u16,
    /// Keep all DDS traffic on 127.0.0.1 (see the [module docs](self)).
    pub localhost: bool,
    /// The ROS 2 topic of the tracked objects (`autoware_perception_msgs/msg/TrackedObjects`).
    pub tracked_topic: String,
    /// The ROS 2 topic of the ego's odometry (`nav_msgs/msg/Odometry`).
    pub odometry_topic: String,
    /// The ROS 2 topic of the predictions (`autoware_perception_msgs/msg/PredictedObjects`).
    pub output_topic: String,
    /// Print [`Stats::summary`] on stderr this often (`None`: only when stopping).
    pub report_every: Option<Duration>,
    /// Stop after this many answered cycles (`None`: run until the stop flag).
    pub max_cycles: Option<usize>,
}

impl Default for DdsOptions {
    /// Domain 0, all interfaces, Autoware's topics, a report every 10 s, no cycle limit.
    fn default() -> Self {
        DdsOptions {
            domain: 0,
            localhost: false,
            tracked_topic: TRACKED_TOPIC.into(),
            odometry_topic: ODOMETRY_TOPIC.into(),
            output_topic: OUTPUT_TOPIC.into(),
            report_every: Some(Duration::from_secs(10)),
            max_cycles: None,
        }
    }
}

/// Autoware's QoS for the prediction stage's subscriptions and publisher: reliable, volatile,
/// keep-last 1.
pub fn autoware_qos() -> QosPolicies {
    QosPolicyBuilder::new()
        .reliability(policy::Reliability::Reliable {
            max_blocking_time: rustdds::Duration::from_millis(100),
        })
        .durability(policy::Durability::Volatile)
        .history(policy::History::KeepLast { depth: 1 })
        .build()
}

/// One message's CDR payload as the wire carries it: the 4-byte encapsulation header, then
/// the fields (what [`Message::to_cdr`] writes and [`Message::from_cdr`] reads).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct CdrBytes(pub Vec<u8>);

/// The rustdds (de)serializer adapter of [`CdrBytes`].
///
/// rustdds hands a reader's adapter the payload *after* the encapsulation header and the
/// header's representation identifier apart (its two options bytes are not passed on), and
/// takes a writer's payload without the header with the identifier apart. The adapter puts the
/// header back (`identifier, 00 00`) for every identifier, so that the codec, not rustdds,
/// decides what it reads (CDR little or big endian, or an error naming the encoding), and
/// strips it from what the codec wrote, which must be CDR little endian (`00 01`).
#[derive(Clone, Copy, Debug)]
pub struct CdrAdapter;

/// Every encapsulation identifier a payload can carry: the adapter takes them all and leaves
/// the verdict to the codec.
const ENCODINGS: &[RepresentationIdentifier] = &[
    RepresentationIdentifier::CDR_LE,
    RepresentationIdentifier::CDR_BE,
    RepresentationIdentifier::PL_CDR_LE,
    RepresentationIdentifier::PL_CDR_BE,
    RepresentationIdentifier::CDR2_LE,
    RepresentationIdentifier::CDR2_BE,
    RepresentationIdentifier::PL_CDR2_LE,
    RepresentationIdentifier::PL_CDR2_BE,
    RepresentationIdentifier::D_CDR_LE,
    RepresentationIdentifier::D_CDR_BE,
    RepresentationIdentifier::XML,
];

impl DeserializerAdapter<CdrBytes> for CdrAdapter {
    type Error = Error;
    type Decoded = CdrBytes;

    fn supported_encodings() -> &'static [RepresentationIdentifier] {
        ENCODINGS
    }

    fn transform_decoded(decoded: CdrBytes) -> CdrBytes {
        decoded
    }
}

impl DefaultDecoder<CdrBytes> for CdrAdapter {
    type Decoder = CdrDecoder;
    const DECODER: CdrDecoder = CdrDecoder;
}

/// The decoder of [`CdrAdapter`]: the header put back before the bytes.
#[derive(Clone, Copy, Debug)]
pub struct CdrDecoder;

impl<'de> Decode<'de, CdrBytes> for CdrDecoder {
    type Error = Error;

    fn decode_bytes(
        self,
        input_bytes: &'de [u8],
        encoding: RepresentationIdentifier,
    ) -> Result<CdrBytes> {
        let mut bytes = Vec::with_capacity(4 + input_bytes.len());
        bytes.extend_from_slice(&encoding.to_bytes());
        bytes.extend_from_slice(&[0, 0]);
        bytes.extend_from_slice(input_bytes);
        Ok(CdrBytes(bytes))
    }
}

impl SerializerAdapter<CdrBytes> for CdrAdapter {
    type Error = Error;

    fn output_encoding() -> RepresentationIdentifier {
        RepresentationIdentifier::CDR_LE
    }

    fn to_bytes(value: &CdrBytes) -> Result<rustdds::bytes::Bytes> {
        match value.0.get(..4) {
            Some([0, 1, _, _]) => Ok(rustdds::bytes::Bytes::copy_from_slice(&value.0[4..])),
            _ => Err(Error::Internal(format!(
                "DDS: a payload to publish does not start with the CDR little-endian \
                 encapsulation header 00 01: {:02x?}",
                &value.0[..value.0.len().min(4)]
            ))),
        }
    }
}

type Reader = DataReader<CdrBytes, CdrAdapter>;
type Writer = DataWriter<CdrBytes, CdrAdapter>;

/// A DDS set-up failure as the crate's error, with rustdds's message.
fn create_error(what: &str, e: rustdds::dds::CreateError) -> Error {
    match e {
        rustdds::dds::CreateError::Io(source) => Error::Io {
            path: PathBuf::from(format!("DDS: {what}")),
            source,
        },
        other => Error::Internal(format!("DDS: {what}: {other}")),
    }
}

/// The DDS participant with the node's two readers and its writer.
pub struct DdsNode {
    options: DdsOptions,
    // Kept alive for the readers and writer (dropping it ends rustdds's threads).
    _participant: DomainParticipant,
    tracked: Reader,
    odometry: Reader,
    writer: Writer,
}

impl DdsNode {
    /// Joins domain `options.domain` and creates the subscriptions and the publisher
    /// (Autoware's QoS, [`autoware_qos`]). Errors: DDS set-up failures (`Error::Io` for the
    /// sockets, `Error::Internal` otherwise), with the DDS message.
    pub fn new(options: DdsOptions) -> Result<DdsNode> {
        let mut builder = DomainParticipantBuilder::new(options.domain);
        if options.localhost {
            builder = builder
                .with_only_networks([IpAddr::V4(Ipv4Addr::LOCALHOST)])
                .same_host_loopback(true);
        }
        let participant = builder
            .build()
            .map_err(|e| create_error(&format!("joining domain {}", options.domain), e))?;
        let qos = autoware_qos();
        let subscriber = participant
            .create_subscriber(&qos)
            .map_err(|e| create_error("creating the subscriber", e))?;
        let publisher = participant
            .create_publisher(&qos)
            .map_err(|e| create_error("creating the publisher", e))?;
        let topic = |ros: &str, ty: &str| {
            participant
                .create_topic(dds_topic(ros), dds_type(ty), &qos, TopicKind::NoKey)
                .map_err(|e| create_error(&format!("creating topic {ros}"), e))
        };
        let tracked_topic = topic(&options.tracked_topic, TrackedObjects::NAME)?;
        let odometry_topic = topic(&options.odometry_topic, Odometry::NAME)?;
        let output_topic = topic(&options.output_topic, PredictedObjects::NAME)?;
        let tracked = subscriber
            .create_datareader_no_key::<CdrBytes, CdrAdapter>(&tracked_topic, Some(qos.clone()))
            .map_err(|e| create_error(&format!("subscribing {}", options.tracked_topic), e))?;
        let odometry = subscriber
            .create_datareader_no_key::<CdrBytes, CdrAdapter>(&odometry_topic, Some(qos.clone()))
            .map_err(|e| create_error(&format!("subscribing {}", options.odometry_topic), e))?;
        let writer = publisher
            .create_datawriter_no_key::<CdrBytes, CdrAdapter>(&output_topic, Some(qos))
            .map_err(|e| create_error(&format!("publishing {}", options.output_topic), e))?;
        Ok(DdsNode {
            options,
            _participant: participant,
            tracked,
            odometry,
            writer,
        })
    }

    /// The options.
    pub fn options(&self) -> &DdsOptions {
        &self.options
    }

    /// Runs `node` on DDS until `stop` is set or `max_cycles` cycles were answered (see the
    /// [module docs](self) for the loop); returns the statistics (their summary was printed).
    /// Errors: the DDS background threads failing (a publish that cannot reach them).
    pub fn run(self, mut node: Node, stop: Arc<AtomicBool>) -> Result<RunReport> {
        let DdsNode {
            options,
            _participant,
            tracked,
            odometry,
            writer,
        } = self;
        let (sender, inbox) = mpsc::channel();
        let reader_stop = Arc::new(AtomicBool::new(false));
        let undecodable = Arc::new(AtomicU64::new(0));
        let reader = {
            let reader_stop = reader_stop.clone();
            let undecodable = undecodable.clone();
            let topics = [
                options.odometry_topic.clone(),
                options.tracked_topic.clone(),
            ];
            std::thread::Builder::new()
                .name("jam-ros-dds-reader".into())
                .spawn(move || {
                    read_loop(
                        Readers {
                            odometry,
                            tracked,
                            topics,
                        },
                        sender,
                        reader_stop,
                        undecodable,
                    )
                })
                .map_err(|e| Error::Internal(format!("DDS: starting the reader thread: {e}")))?
        };

        let mut report = RunReport::default();
        let mut next_report = options.report_every.map(|every| Instant::now() + every);
        let result = loop {
            if stop.load(Ordering::Relaxed) {
                break Ok(());
            }
            if options
                .max_cycles
                .is_some_and(|n| report.stats.cycles() >= n)
            {
                break Ok(());
            }
            if let (Some(at), Some(every)) = (next_report, options.report_every)
                && Instant::now() >= at
            {
                eprintln!("jam-ros: {}", report.stats.summary());
                next_report = Some(Instant::now() + every);
            }
            let wait = next_report
                .map(|at| at.saturating_duration_since(Instant::now()))
                .unwrap_or(IDLE_TICK)
                .min(IDLE_TICK);
            let first = match inbox.recv_timeout(wait) {
                Ok(m) => m,
                Err(mpsc::RecvTimeoutError::Timeout) => continue,
                Err(mpsc::RecvTimeoutError::Disconnected) => {
                    break Err(Error::Internal(
                        "DDS: the reader thread stopped unexpectedly".into(),
                    ));
                }
            };
            // Everything handed over so far: odometry in order, the newest tracked objects.
            let mut newest: Option<(TrackedObjects, Instant)> = None;
            for input in std::iter::once(first).chain(inbox.try_iter()) {
                match input {
                    Input::Odometry(o) => {
                        report.odometry += 1;
                        for w in node.on_odometry(&o) {
                            eprintln!("warning: odometry {}: {w}", stamp(&o.header.stamp));
                        }
                    }
                    Input::Tracked(t, received) => {
                        if newest.replace((*t, received)).is_some() {
                            report.superseded += 1;
                        }
                    }
                }
            }
            let Some((tracked, received)) = newest else {
                continue;
            };
            let cycle = node.on_tracked(&tracked);
            let prefix = stamp(&tracked.header.stamp);
            for w in &cycle.warnings {
                eprintln!("warning: {prefix}: {w}");
            }
            match writer.write(CdrBytes(cycle.output.to_cdr()), None) {
                Ok(()) => {}
                Err(rustdds::dds::WriteError::Poisoned { reason, .. }) => {
                    break Err(Error::Internal(format!(
                        "DDS: publishing on {}: {reason}",
                        options.output_topic
                    )));
                }
                Err(e) => {
                    eprintln!(
                        "warning: {prefix}: publishing on {} failed: {e}",
                        options.output_topic
                    );
                    continue;
                }
            }
            report.stats.record(&cycle, received.elapsed());
        };
        // Let subscribers take the last output before the participant goes.
        let _ = writer.wait_for_acknowledgments(FLUSH_WAIT);
        reader_stop.store(true, Ordering::Relaxed);
        if reader.join().is_err() {
            eprintln!("warning: the DDS reader thread panicked");
        }
        report.undecodable = undecodable.load(Ordering::Relaxed);
        eprintln!(
            "jam-ros: {}; {} odometry messages, {} tracked-objects messages superseded by a \
             newer one before their cycle, {} undecodable messages",
            report.stats.summary(),
            report.odometry,
            report.superseded,
            report.undecodable
        );
        result.map(|()| report)
    }
}

/// What [`DdsNode::run`] did.
#[derive(Clone, Debug, Default)]
pub struct RunReport {
    /// The answered cycles.
    pub stats: Stats,
    /// Odometry messages taken.
    pub odometry: u64,
    /// Tracked-objects messages not answered because a newer one arrived before their cycle.
    pub superseded: u64,
    /// Messages that did not decode (each a warning on stderr naming its topic).
    pub undecodable: u64,
}

/// What the reader thread hands to the node thread.
enum Input {
    Odometry(Box<Odometry>),
    Tracked(Box<TrackedObjects>, Instant),
}

/// `sec.nanosec` of a stamp.
fn stamp(t: &Time) -> String {
    format!("stamp {}.{:09}", t.sec, t.nanosec)
}

const ODOMETRY: Token = Token(0);
const TRACKED: Token = Token(1);

/// The readers of the reader thread, and their topics (odometry's, tracked objects').
struct Readers {
    odometry: Reader,
    tracked: Reader,
    topics: [String; 2],
}

/// The reader thread: waits on both readers, hands over odometry first, then tracked objects
/// (see the [module docs](self)), until `stop` is set or the node thread is gone; counts the
/// messages that do not decode in `undecodable`.
fn read_loop(
    readers: Readers,
    sender: mpsc::Sender<Input>,
    stop: Arc<AtomicBool>,
    undecodable: Arc<AtomicU64>,
) {
    let Readers {
        mut odometry,
        mut tracked,
        topics: [odometry_topic, tracked_topic],
    } = readers;
    let bad = |topic: &str, e: &dyn std::fmt::Display| {
        undecodable.fetch_add(1, Ordering::Relaxed);
        eprintln!("warning: undecodable message on {topic}: {e}");
    };
    let poll = Poll::new().and_then(|poll| {
        poll.registry()
            .register(&mut odometry, ODOMETRY, Interest::READABLE)?;
        poll.registry()
            .register(&mut tracked, TRACKED, Interest::READABLE)?;
        Ok(poll)
    });
    // Without a poll, fall back to looking every few milliseconds.
    let mut poll = match poll {
        Ok(p) => Some(p),
        Err(e) => {
            eprintln!("warning: DDS: cannot wait on the readers ({e}); polling every 2 ms");
            None
        }
    };
    let mut events = Events::with_capacity(8);
    while !stop.load(Ordering::Relaxed) {
        match &mut poll {
            Some(p) => {
                if let Err(e) = p.poll(&mut events, Some(IDLE_TICK))
                    && e.kind() != std::io::ErrorKind::Interrupted
                {
                    eprintln!("warning: DDS: waiting on the readers: {e}");
                    std::thread::sleep(Duration::from_millis(2));
                }
            }
            None => std::thread::sleep(Duration::from_millis(2)),
        }
        for bytes in take_all(&mut odometry, &odometry_topic, &bad) {
            match Odometry::from_cdr(&bytes.0) {
                Ok(o) => {
                    if sender.send(Input::Odometry(Box::new(o))).is_err() {
                        return;
                    }
                }
                Err(e) => bad(&odometry_topic, &e),
            }
        }
        for (bytes, received) in take_all(&mut tracked, &tracked_topic, &bad)
            .into_iter()
            .map(|b| (b, Instant::now()))
        {
            match TrackedObjects::from_cdr(&bytes.0) {
                Ok(t) => {
                    if sender.send(Input::Tracked(Box::new(t), received)).is_err() {
                        return;
                    }
                }
                Err(e) => bad(&tracked_topic, &e),
            }
        }
    }
}

/// Every sample the reader holds now, oldest first; read errors go to `bad` with `topic`.
fn take_all(
    reader: &mut Reader,
    topic: &str,
    bad: &dyn Fn(&str, &dyn std::fmt::Display),
) -> Vec<CdrBytes> {
    let mut out = Vec::new();
    // A read error consumes the sample it concerns; a bounded number of retries drains the
    // rest.
    for _ in 0..64 {
        match reader.take(usize::MAX, ReadCondition::not_read()) {
            Ok(samples) if samples.is_empty() => break,
            Ok(samples) => out.extend(samples.into_iter().map(|s| s.into_value())),
            Err(e) => bad(topic, &e),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::msg::Header;

    fn tracked() -> TrackedObjects {
        TrackedObjects {
            header: Header {
                stamp: Time {
                    sec: 7,
                    nanosec: 100_000_000,
                },
                frame_id: "map".into(),
            },
            objects: vec![Default::default()],
        }
    }

    #[test]
    fn the_adapter_strips_and_restores_the_encapsulation_header() {
        let message = tracked();
        let cdr = message.to_cdr();
        let body = CdrAdapter::to_bytes(&CdrBytes(cdr.clone())).expect("CDR_LE");
        assert_eq!(&body[..], &cdr[4..]);
        assert_eq!(
            CdrAdapter::output_encoding(),
            RepresentationIdentifier::CDR_LE
        );
        let back = CdrAdapter::from_bytes(&body, RepresentationIdentifier::CDR_LE).expect("bytes");
        assert_eq!(&back.0[..4], &[0, 1, 0, 0]);
        assert_eq!(TrackedObjects::from_cdr(&back.0).expect("decodes"), message);
    }

    #[test]
    fn a_big_endian_payload_gets_its_header_and_decodes() {
        // The same message written big endian: header 00 00 00 00, then the fields.
        let mut be = vec![0, 0, 0, 0];
        be.extend_from_slice(&7i32.to_be_bytes());
        be.extend_from_slice(&100_000_000u32.to_be_bytes());
        be.extend_from_slice(&4u32.to_be_bytes());
        be.extend_from_slice(b"map\0");
        be.extend_from_slice(&0u32.to_be_bytes());
        let back =
            CdrAdapter::from_bytes(&be[4..], RepresentationIdentifier::CDR_BE).expect("bytes");
        assert_eq!(back.0, be);
        let decoded = TrackedObjects::from_cdr(&back.0).expect("CDR_BE decodes");
        assert_eq!(decoded.header, tracked().header);
        assert!(decoded.objects.is_empty());
    }

    #[test]
    fn another_encoding_is_left_to_the_codec_to_refuse() {
        let back = CdrAdapter::from_bytes(&[0; 8], RepresentationIdentifier::CDR2_LE)
            .expect("the adapter takes it");
        assert_eq!(&back.0[..4], &[0, 0x11, 0, 0]);
        let e = TrackedObjects::from_cdr(&back.0).expect_err("the codec refuses XCDR2");
        assert!(e.to_string().contains("encapsulation"), "{e}");
    }

    #[test]
    fn only_little_endian_cdr_is_published() {
        let mut cdr = tracked().to_cdr();
        cdr[1] = 0;
        let e = CdrAdapter::to_bytes(&CdrBytes(cdr)).expect_err("not CDR_LE");
        assert!(e.to_string().contains("00 01"), "{e}");
        assert!(CdrAdapter::to_bytes(&CdrBytes(vec![0, 1])).is_err());
    }

    #[test]
    fn the_qos_is_autowares() {
        let qos = autoware_qos();
        assert!(qos.is_reliable());
        assert!(qos.is_volatile());
        assert_eq!(qos.history(), Some(policy::History::KeepLast { depth: 1 }));
    }
}
