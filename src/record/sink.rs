//! [`RecorderSink`]: the run loop's [`Sink`] that records a run to MCAP, topic by topic as the
//! ROS 2 node publishes it.
//!
//! # Threads
//! The run loop's thread only copies the numbers of each print point ([`PointSample`], a few
//! hundred bytes, no allocation) into a batch of up to 64 items; full batches (and any batch
//! holding an event or guidance traffic, or older than 20 ms) go through a bounded queue to an
//! encoding thread, which builds and encodes the messages (`encode`), hands them to the
//! [`Recorder`]'s writer thread and returns the emptied batch for reuse. The queue blocks the
//! run when full (nothing is dropped). While batches flow, the encoding thread polls the queue
//! every millisecond instead of being woken per batch. A print point thus costs the run loop a
//! copy into memory it owns; the queue's shared counters (whose cache lines bounce between the
//! two cores) are touched once per batch, not per point.
//!
//! # Topics (the ROS 2 contract; QoS as the `ros` module offers them)
//! | topic | type | QoS | written |
//! |---|---|---|---|
//! | `/clock` | `rosgraph_msgs/Clock` | best effort, volatile, keep last 1 | at every print point or event whose time is later than the last clock written (so `/clock` never runs backwards when a separated vehicle is flown after its parent) |
//! | `<ns>/<vehicle>/state` | `mats_msgs/VehicleState` | reliable, volatile, keep last 10 | every print point |
//! | `<ns>/<vehicle>/odom` | `nav_msgs/Odometry` | reliable, volatile, keep last 10 | every print point |
//! | `/tf` | `tf2_msgs/TFMessage` | reliable, volatile, keep last 100 | every print point: `mats_<frame>` → `<vehicle>/base_link` and `mats_<frame>` → `earth` |
//! | `/tf_static` | `tf2_msgs/TFMessage` | reliable, transient local, keep last 1 | once, at the first print point: `earth` → `launch_site` |
//! | `<ns>/events` | `mats_msgs/PhaseEvent` | reliable, transient local, keep last 100 | every phase event, plus `RUN_START`/`ERROR` (below) |
//! | `<ns>/<vehicle>/guidance/query` | `mats_msgs/GuidanceQuery` | reliable, volatile, keep last 10 | every guidance interrupt, once ([`Sink::guidance`] / [`Sink::guidance_answer`]), or [`RecorderSink::record_query`] |
//! | `<ns>/<vehicle>/guidance/command` | `mats_msgs/GuidanceCommand` | reliable, volatile, keep last 10 | every answer a link returned, as received ([`Sink::guidance_answer`]), or [`RecorderSink::record_command`] |
//!
//! # Guidance
//! A query is written at its interrupt's sim time, with the state of the interrupt, the
//! vehicle's engine count and the phase's timeout (0 = none). An answer is written as the
//! link returned it (before validation: a rejected answer is recorded too), at the log time of
//! the query at which it was received, stamped with the time of the query it answers. A
//! query without an answer timed out; the policy's command is not written (the `TIMEOUT`
//! event says what applied). When [`Sink::guidance`] reports a command applied at another
//! interrupt than the one it answers (real-time mode), an `INTERRUPT` event "guidance command
//! M applied at interrupt N" records where ([`RecorderSink::record_applied`]); a command that
//! was applied but never reported as received is written then, at interrupt N.
//! [`super::RecordedGuidance`] reads all of this back for `mats rerun`.
//!
//! `<vehicle>` in a topic is the deck name with every character other than a letter, digit or
//! `_` replaced by `_` (and `_` put before a leading digit), as ROS 2 names require; the
//! `vehicle` fields keep the deck name.
//!
//! # Time
//! `log_time`, `publish_time` and every `header.stamp` are the simulation time of the print
//! point or event, in ns since the mission's T = 0: `t_s · 1e9` rounded to the nearest ns (half
//! away from zero). That is exact for times below 2^53 ns (104 days); beyond, the spacing of
//! `f64` seconds itself exceeds 1 ns. Times before T = 0 cannot be recorded (MCAP log times are
//! unsigned): such a run fails with [`RecordError::SimTime`] (run it with `--no-record`).
//! Nothing in a recording depends on the wall clock, so the same deck gives the same messages.
//!
//! # Events
//! `PhaseStart` → `PHASE_START`; `PhaseEnd` → `PHASE_END` with the criterion text; `Jump` →
//! `JUMP`; for these two `next_phase` is the phase that starts next, known when the vehicle's
//! next phase start (or mass change) arrives, so they are written then, at their own log time
//! (the vehicle's flight end or another vehicle's event leaves `next_phase` = `phase`).
//! `Jettison` → `JETTISON`; `RunEnd` → `RUN_END`; `Interrupt`, `Timeout`, `CommandRejected`
//! → `INTERRUPT`, `TIMEOUT`, `COMMAND_REJECTED`. Each vehicle's first event is preceded by a
//! `RUN_START` (a separating vehicle's `Separation` event becomes its `RUN_START`, detail
//! kept). [`RecorderSink::record_error`] writes `ERROR`.
//!
//! Attitude, body rates and sensed acceleration come from [`super::body_state`], the one place to fill
//! them when the engine has attitude (3DOF today: identity, zero).

use super::convert::{PointSample, DEFAULT_NAMESPACE};
use super::encode::Encoder;
use super::{RecordError, Recorder, RecordingStats};
use crate::cosim::Command;
use crate::interface::mats_msgs::{GuidanceCommand, GuidanceQuery};
use crate::mission::run::PrintPoint;
use crate::mission::{Mission, PhaseEventRecord, Sink};
use std::collections::HashSet;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, Receiver, SyncSender, TryRecvError};
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// Items the queue to the encoding thread holds (in batches) before the run loop waits (about 300 kB, so
/// the slots stay in cache; 1024 print points are several poll intervals of the fastest run).
const QUEUE_CAPACITY: usize = 1024;
/// Items per batch handed to the encoding thread.
const BATCH: usize = 64;
/// Batches the queue holds.
const QUEUE_BATCHES: usize = QUEUE_CAPACITY / BATCH;
/// Longest a print point waits in an unsent batch, wall clock (checked every 8 points).
const BATCH_AGE: Duration = Duration::from_millis(20);
/// How often the encoding thread looks at its queue while items flow.
const POLL_INTERVAL: Duration = Duration::from_millis(1);
/// How long after the last item the encoding thread keeps polling before it blocks.
const BUSY_WINDOW: Duration = Duration::from_millis(50);

/// Options of a [`RecorderSink`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SinkOptions {
    /// Namespace of every mats topic except `/clock`, `/tf`, `/tf_static`; absolute, no
    /// trailing slash (default `/mats`).
    pub namespace: String,
}

impl Default for SinkOptions {
    fn default() -> Self {
        Self { namespace: DEFAULT_NAMESPACE.to_string() }
    }
}

/// What the run loop hands to the encoding thread.
enum Item {
    Point { vehicle: usize, phase: u32, sample: PointSample },
    NewVehicle(String),
    Event(PhaseEventRecord),
    Query(Box<GuidanceQuery>),
    Interrupt { vehicle: usize, phase: u32, sequence: u64, kind: u8, sample: PointSample },
    Answer { vehicle: usize, at_sequence: u64, command: Box<Command> },
    Command(String, Box<GuidanceCommand>),
    Applied { vehicle: String, phase: u32, t_s: f64, command_sequence: u64, interrupt_sequence: u64 },
    Error(String),
}

/// Records a run: a [`Sink`] for [`crate::mission::run()`] that writes print points and events as
/// the ROS 2 messages of the module doc. A failed write (disk full) or a time that cannot be
/// recorded makes [`cancelled`](Sink::cancelled) true, so the run stops within a few steps;
/// the error is returned by [`finish`](Self::finish), which must be called on every path (it
/// writes the pending phase end and the file's summary).
pub struct RecorderSink {
    tx: Option<SyncSender<Vec<Item>>>,
    /// Emptied batches coming back from the encoding thread.
    spare: Receiver<Vec<Item>>,
    batch: Vec<Item>,
    batch_started: Instant,
    worker: Option<JoinHandle<Result<RecordingStats, RecordError>>>,
    failed: Arc<AtomicBool>,
    path: PathBuf,
    vehicles: Vec<String>,
    current: usize,
    /// The last (vehicle, query sequence) written, so a query is written once.
    last_query: Option<(usize, u64)>,
    /// (vehicle, command sequence) of every answer written.
    answered: HashSet<(usize, u64)>,
}

impl RecorderSink {
    /// Records `mission` into `recorder`: creates `/clock`, `/tf`, `/tf_static`, `<ns>/events`
    /// and each vehicle's state and odometry channels, in that order, and starts the encoding
    /// thread.
    pub fn new(recorder: Recorder, mission: &Mission, options: &SinkOptions) -> Result<Self, RecordError> {
        let path = recorder.path().to_path_buf();
        let encoder = Encoder::new(recorder, mission, options)?;
        let (tx, rx) = mpsc::sync_channel(QUEUE_BATCHES);
        let (spare_tx, spare) = mpsc::sync_channel(QUEUE_BATCHES + 2);
        let failed = Arc::new(AtomicBool::new(false));
        let flag = Arc::clone(&failed);
        let worker = std::thread::Builder::new()
            .name("mats-record-encode".to_string())
            .spawn(move || encode_loop(encoder, rx, spare_tx, flag))
            .map_err(|source| RecordError::Create { path: path.clone(), source })?;
        Ok(Self {
            tx: Some(tx),
            spare,
            batch: Vec::with_capacity(BATCH),
            batch_started: Instant::now(),
            worker: Some(worker),
            failed,
            path,
            vehicles: mission.vehicles.iter().map(|v| v.name.clone()).collect(),
            current: 0,
            last_query: None,
            answered: HashSet::new(),
        })
    }

    /// Queues a print point: into the batch, sent when full or old.
    fn send_point(&mut self, item: Item) {
        if self.batch.is_empty() {
            self.batch_started = Instant::now();
        }
        self.batch.push(item);
        let n = self.batch.len();
        if n >= BATCH || (n.is_multiple_of(8) && self.batch_started.elapsed() >= BATCH_AGE) {
            self.flush_batch();
        }
    }

    /// Queues an item and sends the batch at once (events and guidance are rare and may be
    /// followed by a long wait for a guidance node).
    fn send(&mut self, item: Item) {
        self.batch.push(item);
        self.flush_batch();
    }

    /// Hands the batch to the encoding thread, taking a returned one (or a new one) in its place.
    fn flush_batch(&mut self) {
        if self.batch.is_empty() {
            return;
        }
        let next = self.spare.try_recv().unwrap_or_else(|_| Vec::with_capacity(BATCH));
        let full = std::mem::replace(&mut self.batch, next);
        if let Some(tx) = &self.tx {
            if tx.send(full).is_err() {
                // The encoding thread is gone (it panicked); finish reports it.
                self.failed.store(true, Ordering::Relaxed);
            }
        }
    }

    /// Index of vehicle `name` in the encoder's order, announcing a vehicle it has not seen.
    fn vehicle_index(&mut self, name: &str) -> usize {
        if self.vehicles.get(self.current).is_some_and(|v| v == name) {
            return self.current;
        }
        let i = match self.vehicles.iter().position(|v| v == name) {
            Some(i) => i,
            None => {
                self.vehicles.push(name.to_string());
                self.send(Item::NewVehicle(name.to_string()));
                self.vehicles.len() - 1
            }
        };
        self.current = i;
        i
    }

    /// Records a guidance query (lockstep and real-time modes alike) on
    /// `<ns>/<vehicle>/guidance/query`, vehicle = `q.state.vehicle`, at its `header.stamp`.
    pub fn record_query(&mut self, q: &GuidanceQuery) {
        self.send(Item::Query(Box::new(q.clone())));
    }

    /// Records the guidance command `c` received for `vehicle` on
    /// `<ns>/<vehicle>/guidance/command`, at its `header.stamp` (the sim time of the query it
    /// answers).
    pub fn record_command(&mut self, vehicle: &str, c: &GuidanceCommand) {
        self.send(Item::Command(vehicle.to_string(), Box::new(c.clone())));
    }

    /// Records, in real-time mode, that the command answering query `command_sequence` was
    /// applied at the interrupt of query `interrupt_sequence` (sim time `t_s`, `phase`), as an
    /// `INTERRUPT` event on `<ns>/events` whose detail [`super::applied_from_event`] parses back.
    pub fn record_applied(
        &mut self,
        vehicle: &str,
        phase: u32,
        t_s: f64,
        command_sequence: u64,
        interrupt_sequence: u64,
    ) {
        self.send(Item::Applied { vehicle: vehicle.to_string(), phase, t_s, command_sequence, interrupt_sequence });
    }

    /// Records that the run stopped on an error: an `ERROR` event with `message` as detail, at
    /// the time, vehicle and phase of the last recorded print point or event.
    pub fn record_error(&mut self, message: &str) {
        self.send(Item::Error(message.to_string()));
    }

    /// Writes everything queued, the waiting phase end and the file's summary, and returns
    /// what the file holds; or the first error met (a failed write, a time before T = 0), after
    /// finishing the file as far as it can be.
    pub fn finish(mut self) -> Result<RecordingStats, RecordError> {
        self.finish_inner()
    }

    fn finish_inner(&mut self) -> Result<RecordingStats, RecordError> {
        self.flush_batch();
        drop(self.tx.take());
        match self.worker.take().map(JoinHandle::join) {
            Some(Ok(result)) => result,
            _ => Err(RecordError::WorkerPanicked { path: self.path.clone() }),
        }
    }
}

impl Drop for RecorderSink {
    fn drop(&mut self) {
        if self.worker.is_some() {
            match self.finish_inner() {
                Ok(_) => {
                    eprintln!("mats: recording {} was not finished explicitly; finished on drop", self.path.display())
                }
                Err(e) => eprintln!("mats: recording could not be finished on drop: {e}"),
            }
        }
    }
}

impl Sink for RecorderSink {
    fn print_point(&mut self, p: &PrintPoint) -> std::io::Result<()> {
        let vehicle = self.vehicle_index(p.vehicle);
        self.send_point(Item::Point { vehicle, phase: p.phase, sample: PointSample::of(p.d) });
        Ok(())
    }

    fn event(&mut self, e: &PhaseEventRecord) -> std::io::Result<()> {
        self.vehicle_index(&e.vehicle);
        self.send(Item::Event(e.clone()));
        Ok(())
    }

    fn guidance(&mut self, query: &crate::cosim::GuidanceQuery, applied: Option<&Command>) -> std::io::Result<()> {
        let vehicle = self.write_interrupt(query);
        if let Some(c) = applied.filter(|c| c.sequence != query.sequence) {
            if self.answered.insert((vehicle, c.sequence)) {
                let command = Box::new(c.clone());
                self.send(Item::Answer { vehicle, at_sequence: query.sequence, command });
            }
            self.record_applied(query.vehicle, query.phase, query.state.s.t_s, c.sequence, query.sequence);
        }
        Ok(())
    }

    fn guidance_answer(&mut self, query: &crate::cosim::GuidanceQuery, answer: &Command) -> std::io::Result<()> {
        let vehicle = self.write_interrupt(query);
        self.answered.insert((vehicle, answer.sequence));
        self.send(Item::Answer { vehicle, at_sequence: query.sequence, command: Box::new(answer.clone()) });
        Ok(())
    }

    fn cancelled(&self) -> bool {
        self.failed.load(Ordering::Relaxed)
    }
}

impl RecorderSink {
    /// Queues the query of an interrupt unless it was queued already; returns the vehicle index.
    fn write_interrupt(&mut self, q: &crate::cosim::GuidanceQuery) -> usize {
        let vehicle = self.vehicle_index(q.vehicle);
        if self.last_query != Some((vehicle, q.sequence)) {
            self.last_query = Some((vehicle, q.sequence));
            let mut sample = PointSample::of(q.state);
            sample.body.attitude = q.attitude;
            sample.body.body_rates_rad_s = q.body_rates_rad_s;
            sample.body.sensed_accel_body_m_s2 = q.sensed_accel_body_m_s2;
            let (phase, sequence, kind) = (q.phase, q.sequence, q.kind.code());
            self.send(Item::Interrupt { vehicle, phase, sequence, kind, sample });
        }
        vehicle
    }
}

/// The encoding thread: hands every item of every batch to `enc` until the queue closes,
/// returns the emptied batches through `spare`, then finishes.
fn encode_loop(
    mut enc: Encoder,
    rx: Receiver<Vec<Item>>,
    spare: SyncSender<Vec<Item>>,
    failed: Arc<AtomicBool>,
) -> Result<RecordingStats, RecordError> {
    let mut names: Vec<String> = enc.vehicle_names();
    let mut idle_since: Option<Instant> = None;
    loop {
        let mut batch = match rx.try_recv() {
            Ok(batch) => batch,
            Err(TryRecvError::Disconnected) => break,
            Err(TryRecvError::Empty) => {
                let since = *idle_since.get_or_insert_with(Instant::now);
                if since.elapsed() < BUSY_WINDOW {
                    std::thread::sleep(POLL_INTERVAL);
                    continue;
                }
                match rx.recv() {
                    Ok(batch) => batch,
                    Err(_) => break,
                }
            }
        };
        idle_since = None;
        for item in batch.drain(..) {
            match item {
                Item::Point { vehicle, phase, sample } => enc.point(&names[vehicle], phase, &sample),
                Item::NewVehicle(name) => names.push(name),
                Item::Event(e) => enc.event(&e),
                Item::Query(q) => enc.record_query(&q),
                Item::Interrupt { vehicle, phase, sequence, kind, sample } => {
                    enc.interrupt(&names[vehicle], phase, sequence, kind, &sample)
                }
                Item::Answer { vehicle, at_sequence, command } => enc.answer(&names[vehicle], at_sequence, &command),
                Item::Command(v, c) => enc.record_command(&v, &c),
                Item::Applied { vehicle, phase, t_s, command_sequence, interrupt_sequence } => {
                    enc.record_applied(&vehicle, phase, t_s, command_sequence, interrupt_sequence)
                }
                Item::Error(message) => enc.record_error(&message),
            }
        }
        // The run loop may have stopped taking batches back; then this one is just dropped.
        let _ = spare.try_send(batch);
        if enc.error().is_some() {
            failed.store(true, Ordering::Relaxed);
        }
    }
    enc.finish()
}
