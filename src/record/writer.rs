//! The recorder: a writer thread that owns the MCAP writer, fed by a bounded channel.

use super::{Compression, Qos, RecordError, DECK_MEDIA_TYPE, METADATA_NAME, OVERRIDES_ATTACHMENT, TIME_BASE};
use crate::interface::{encode_cdr_into, MessageSchema, RosMessage};
use mcap::records::{MessageHeader, Metadata};
use mcap::{Attachment, McapError};
use sha2::{Digest, Sha256};
use std::borrow::Cow;
use std::collections::BTreeMap;
use std::fs::File;
use std::io::{self, BufWriter, Cursor, Seek, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError, SyncSender, TryRecvError};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// Bytes an MCAP message record adds to its payload (opcode, length, channel, sequence, two
/// times), used to size chunks.
const MESSAGE_RECORD_OVERHEAD: u64 = 1 + 8 + 2 + 4 + 8 + 8;

/// How often the writer thread looks at its queue while messages flow.
const POLL_INTERVAL: Duration = Duration::from_millis(1);

/// While messages flow without a pause, the age of the open chunk is checked every this many.
const AGE_CHECK_EVERY: u32 = 256;

/// How long after the last command the writer thread keeps polling before it blocks.
const BUSY_WINDOW: Duration = Duration::from_millis(50);

/// Metadata keys mats writes itself; `extra_metadata` may not use them.
const RESERVED_KEYS: [&str; 8] =
    ["mats_version", "deck_name", "deck_sha256", "command_line", "overrides", "time_base", "epoch", "time_scale"];

/// What a recording says about the run that made it.
#[derive(Debug, Clone)]
pub struct RecordingInfo {
    /// File name of the deck, e.g. `leo.toml`; the deck attachment is named so.
    pub deck_name: String,
    /// The deck text as read.
    pub deck_text: String,
    /// The `--set PATH=VALUE` overrides, in command-line order.
    pub overrides: Vec<String>,
    /// The command line (argv), recorded shell-quoted.
    pub command_line: Vec<String>,
    /// Version of mats that made the recording.
    pub mats_version: String,
    /// The mission epoch (T = 0), in the mission's time scale.
    pub epoch: hifitime::Epoch,
    /// More `key = value` pairs for the `mats` metadata record; keys may not clash with the
    /// ones mats writes.
    pub extra_metadata: BTreeMap<String, String>,
}

/// Tuning of the recorder; the defaults suit a run that writes up to some 10⁵ messages/s.
#[derive(Debug, Clone)]
pub struct RecorderOptions {
    /// Target uncompressed chunk size, bytes (default 1 MiB). Larger: fewer index records and
    /// better compression; smaller: less lost when the process is killed.
    pub chunk_size_bytes: u64,
    /// Chunk compression (default none).
    pub compression: Compression,
    /// Messages the queue to the writer thread holds before `write` blocks (default 1024).
    pub queue_capacity: usize,
    /// Longest time a written message stays in an unfinished chunk before the chunk is closed
    /// and handed to the OS, wall-clock (default 1 s).
    pub flush_interval: Duration,
}

impl Default for RecorderOptions {
    fn default() -> Self {
        Self {
            chunk_size_bytes: 1024 * 1024,
            compression: Compression::None,
            queue_capacity: 1024,
            flush_interval: Duration::from_secs(1),
        }
    }
}

/// A channel (topic) of a recording, as returned by [`Recorder::channel`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ChannelId(u16);

impl ChannelId {
    /// The MCAP channel id.
    pub fn get(self) -> u16 {
        self.0
    }
}

/// What a finished recording holds, from the MCAP writer's own summary.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RecordingStats {
    /// The file.
    pub path: PathBuf,
    /// Messages written.
    pub message_count: u64,
    /// Messages per topic (every created channel appears, possibly with 0).
    pub topic_message_counts: BTreeMap<String, u64>,
    /// Chunks written.
    pub chunk_count: u32,
    /// Attachments written.
    pub attachment_count: u32,
    /// Metadata records written.
    pub metadata_count: u32,
    /// Earliest log time, ns since T = 0 (None without messages).
    pub start_ns: Option<u64>,
    /// Latest log time, ns since T = 0 (None without messages).
    pub end_ns: Option<u64>,
    /// File size, bytes.
    pub bytes: u64,
}

/// A destination for a recording: a seekable byte sink that can be made durable at the end.
pub trait RecordSink: Write + Seek + Send + 'static {
    /// Makes everything written durable; called once, after the summary. Default: flush.
    fn sync(&mut self) -> io::Result<()> {
        self.flush()
    }
}

impl RecordSink for BufWriter<File> {
    fn sync(&mut self) -> io::Result<()> {
        self.flush()?;
        self.get_ref().sync_all()
    }
}

impl RecordSink for Cursor<Vec<u8>> {}

enum Command {
    Channel {
        id: u16,
        topic: String,
        schema_name: &'static str,
        schema_data: String,
        metadata: BTreeMap<String, String>,
    },
    Message {
        channel: u16,
        sequence: u32,
        log_time: u64,
        publish_time: u64,
        data: Vec<u8>,
    },
    Flush(SyncSender<()>),
}

/// The first write error, shared between the writer thread and the caller.
#[derive(Default)]
struct Failure {
    flag: AtomicBool,
    error: Mutex<Option<Arc<McapError>>>,
}

impl Failure {
    fn set(&self, error: Arc<McapError>) {
        if let Ok(mut slot) = self.error.lock() {
            slot.get_or_insert(error);
        }
        self.flag.store(true, Ordering::Release);
    }

    fn get(&self) -> Option<Arc<McapError>> {
        if !self.flag.load(Ordering::Acquire) {
            return None;
        }
        self.error.lock().ok().and_then(|slot| slot.clone())
    }
}

struct ChannelEntry {
    topic: String,
    schema: &'static MessageSchema,
    qos: Qos,
    next_sequence: u32,
}

/// Writes one MCAP recording on a background thread. Create it, add channels, write
/// messages, then call [`finish`](Self::finish) — on success, on error and on Ctrl-C alike.
pub struct Recorder {
    path: PathBuf,
    tx: Option<SyncSender<Command>>,
    spare: Receiver<Vec<u8>>,
    worker: Option<JoinHandle<Result<RecordingStats, Arc<McapError>>>>,
    failure: Arc<Failure>,
    channels: Vec<ChannelEntry>,
}

impl Recorder {
    /// Creates (truncates) the file at `path` with default options and writes the header,
    /// the deck and override attachments and the `mats` metadata record.
    pub fn create(path: impl AsRef<Path>, info: &RecordingInfo) -> Result<Self, RecordError> {
        Self::create_with(path, info, &RecorderOptions::default())
    }

    /// As [`create`](Self::create), with explicit options.
    pub fn create_with(
        path: impl AsRef<Path>,
        info: &RecordingInfo,
        options: &RecorderOptions,
    ) -> Result<Self, RecordError> {
        let path = path.as_ref().to_path_buf();
        let file = File::create(&path).map_err(|source| RecordError::Create { path: path.clone(), source })?;
        Self::with_sink(BufWriter::with_capacity(64 * 1024, file), path, info, options)
    }

    /// Records into any seekable sink; `label` names it in errors and statistics.
    pub fn with_sink<W: RecordSink>(
        sink: W,
        label: PathBuf,
        info: &RecordingInfo,
        options: &RecorderOptions,
    ) -> Result<Self, RecordError> {
        let metadata = mats_metadata(info)?;
        let write_err = |e: McapError| RecordError::Write { path: label.clone(), source: Arc::new(e) };
        let compression = match options.compression {
            Compression::None => None,
            Compression::Lz4 => Some(mcap::Compression::Lz4),
            Compression::Zstd => Some(mcap::Compression::Zstd),
        };
        let mut writer = mcap::WriteOptions::new()
            .profile("ros2")
            .library(format!("mats {}; {}", info.mats_version, mcap::LIBRARY_IDENTIFIER))
            .compression(compression)
            .compression_threads(0)
            // Chunks are closed by the writer thread (size or age), so each completed chunk
            // reaches the OS at once.
            .chunk_size(None)
            .create(sink)
            .map_err(write_err)?;
        writer
            .attach(&Attachment {
                log_time: 0,
                create_time: 0,
                name: info.deck_name.clone(),
                media_type: DECK_MEDIA_TYPE.to_string(),
                data: Cow::Borrowed(info.deck_text.as_bytes()),
            })
            .map_err(write_err)?;
        if !info.overrides.is_empty() {
            let text = info.overrides.join("\n") + "\n";
            writer
                .attach(&Attachment {
                    log_time: 0,
                    create_time: 0,
                    name: OVERRIDES_ATTACHMENT.to_string(),
                    media_type: "text/plain".to_string(),
                    data: Cow::Owned(text.into_bytes()),
                })
                .map_err(write_err)?;
        }
        writer.write_metadata(&Metadata { name: METADATA_NAME.to_string(), metadata }).map_err(write_err)?;
        writer.flush().map_err(write_err)?;

        let capacity = options.queue_capacity.max(1);
        let (tx, rx) = mpsc::sync_channel(capacity);
        let (spare_tx, spare) = mpsc::sync_channel(capacity + 1);
        let failure = Arc::new(Failure::default());
        let worker_state = Worker {
            writer,
            rx,
            spare: spare_tx,
            failure: Arc::clone(&failure),
            path: label.clone(),
            chunk_size: options.chunk_size_bytes.max(1),
            flush_interval: options.flush_interval,
            topics: BTreeMap::new(),
        };
        let worker = std::thread::Builder::new()
            .name("mats-record".to_string())
            .spawn(move || worker_state.run())
            .map_err(|source| RecordError::Create { path: label.clone(), source })?;
        Ok(Self { path: label, tx: Some(tx), spare, worker: Some(worker), failure, channels: Vec::new() })
    }

    /// The file (or sink label) being written.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Adds a topic of type `schema` offered with `qos`. Adding the same topic again with the
    /// same type and QoS returns the same id; with another, it is an error.
    pub fn channel(&mut self, topic: &str, schema: &'static MessageSchema, qos: Qos) -> Result<ChannelId, RecordError> {
        validate_topic(topic)?;
        if let Some(i) = self.channels.iter().position(|c| c.topic == topic) {
            let c = &self.channels[i];
            if c.schema.name == schema.name && c.qos == qos {
                return Ok(ChannelId(i as u16 + 1));
            }
            return Err(RecordError::TopicConflict {
                topic: topic.to_string(),
                existing: format!("{} {:?}", c.schema.name, c.qos),
                requested: format!("{} {qos:?}", schema.name),
            });
        }
        let id = u16::try_from(self.channels.len() + 1).map_err(|_| RecordError::TooManyChannels)?;
        let mut metadata = BTreeMap::new();
        metadata.insert("offered_qos_profiles".to_string(), qos.offered_qos_profiles_yaml());
        metadata.insert("topic_type_hash".to_string(), String::new());
        self.send(Command::Channel {
            id,
            topic: topic.to_string(),
            schema_name: schema.name,
            schema_data: schema.ros2msg_data(),
            metadata,
        })?;
        self.channels.push(ChannelEntry { topic: topic.to_string(), schema, qos, next_sequence: 0 });
        Ok(ChannelId(id))
    }

    /// [`channel`](Self::channel) for the type `T`.
    pub fn channel_for<T: RosMessage>(&mut self, topic: &str, qos: Qos) -> Result<ChannelId, RecordError> {
        self.channel(topic, T::SCHEMA, qos)
    }

    /// Encodes `msg` to CDR here and queues it; blocks while the queue is full. `log_time_ns`
    /// is simulation time since T = 0, ns; `publish_time_ns` the time it was (or would be)
    /// published, on the same base. Fails with the writer's error once a write has failed.
    pub fn write<T: RosMessage>(
        &mut self,
        channel: ChannelId,
        log_time_ns: u64,
        publish_time_ns: u64,
        msg: &T,
    ) -> Result<(), RecordError> {
        self.check_failure()?;
        let count = self.channels.len();
        let entry = channel_entry(&mut self.channels, channel, count)?;
        if entry.schema.name != T::SCHEMA.name {
            return Err(RecordError::TypeMismatch {
                topic: entry.topic.clone(),
                channel_type: entry.schema.name,
                message_type: T::SCHEMA.name,
            });
        }
        let mut data = self.spare.try_recv().unwrap_or_default();
        encode_cdr_into(msg, &mut data).map_err(|source| RecordError::Encode { topic: entry.topic.clone(), source })?;
        let sequence = entry.next_sequence;
        entry.next_sequence = sequence.wrapping_add(1);
        self.send(Command::Message {
            channel: channel.0,
            sequence,
            log_time: log_time_ns,
            publish_time: publish_time_ns,
            data,
        })
    }

    /// Queues an already encoded CDR payload (encapsulation header included), e.g. when
    /// copying messages from another recording. The payload is not checked against the type.
    pub fn write_raw(
        &mut self,
        channel: ChannelId,
        log_time_ns: u64,
        publish_time_ns: u64,
        payload: &[u8],
    ) -> Result<(), RecordError> {
        self.check_failure()?;
        let count = self.channels.len();
        let entry = channel_entry(&mut self.channels, channel, count)?;
        let mut data = self.spare.try_recv().unwrap_or_default();
        data.clear();
        data.extend_from_slice(payload);
        let sequence = entry.next_sequence;
        entry.next_sequence = sequence.wrapping_add(1);
        self.send(Command::Message {
            channel: channel.0,
            sequence,
            log_time: log_time_ns,
            publish_time: publish_time_ns,
            data,
        })
    }

    /// Closes the current chunk and hands everything written so far to the OS; when this
    /// returns, those messages survive a crash of the process.
    pub fn flush(&mut self) -> Result<(), RecordError> {
        let (ack_tx, ack_rx) = mpsc::sync_channel(1);
        self.send(Command::Flush(ack_tx))?;
        ack_rx.recv().map_err(|_| self.stopped_error())
    }

    /// Writes the summary and footer, syncs the file and returns what it holds. Reports the
    /// first write error if any write failed.
    pub fn finish(mut self) -> Result<RecordingStats, RecordError> {
        self.finish_inner()
    }

    fn finish_inner(&mut self) -> Result<RecordingStats, RecordError> {
        drop(self.tx.take());
        let Some(worker) = self.worker.take() else {
            return Err(self.stopped_error());
        };
        match worker.join() {
            Ok(Ok(stats)) => Ok(stats),
            Ok(Err(source)) => Err(RecordError::Write { path: self.path.clone(), source }),
            Err(_) => Err(RecordError::WorkerPanicked { path: self.path.clone() }),
        }
    }

    fn check_failure(&self) -> Result<(), RecordError> {
        match self.failure.get() {
            Some(source) => Err(RecordError::Write { path: self.path.clone(), source }),
            None => Ok(()),
        }
    }

    /// The error to report once the writer thread is gone.
    fn stopped_error(&self) -> RecordError {
        match self.failure.get() {
            Some(source) => RecordError::Write { path: self.path.clone(), source },
            None => RecordError::WorkerPanicked { path: self.path.clone() },
        }
    }

    fn send(&self, cmd: Command) -> Result<(), RecordError> {
        match &self.tx {
            Some(tx) => tx.send(cmd).map_err(|_| self.stopped_error()),
            None => Err(self.stopped_error()),
        }
    }
}

impl Drop for Recorder {
    fn drop(&mut self) {
        if self.worker.is_none() {
            return;
        }
        match self.finish_inner() {
            Ok(stats) => eprintln!(
                "mats: recording {} was not finished explicitly; finished on drop ({} messages)",
                self.path.display(),
                stats.message_count
            ),
            Err(e) => eprintln!("mats: recording could not be finished on drop: {e}"),
        }
    }
}

fn channel_entry(
    channels: &mut [ChannelEntry],
    channel: ChannelId,
    count: usize,
) -> Result<&mut ChannelEntry, RecordError> {
    channels.get_mut(usize::from(channel.0).wrapping_sub(1)).ok_or(RecordError::UnknownChannel { id: channel.0, count })
}

/// The writer thread's state.
struct Worker<W: RecordSink> {
    writer: mcap::Writer<W>,
    rx: Receiver<Command>,
    spare: SyncSender<Vec<u8>>,
    failure: Arc<Failure>,
    path: PathBuf,
    chunk_size: u64,
    flush_interval: Duration,
    topics: BTreeMap<u16, String>,
}

impl<W: RecordSink> Worker<W> {
    fn run(mut self) -> Result<RecordingStats, Arc<McapError>> {
        let failure = Arc::clone(&self.failure);
        let result = match self.write_loop() {
            Ok(()) => self.finish(),
            Err(e) => Err(e),
        };
        result.map_err(|e| {
            let e = Arc::new(e);
            failure.set(Arc::clone(&e));
            e
        })
    }

    /// Writes commands until every sender is gone.
    ///
    /// While messages flow, the queue is polled every [`POLL_INTERVAL`] instead of waited on,
    /// so a sender never has to wake this thread: a wake-up per message (a futex call and a
    /// context switch) cost several times the write itself. After [`BUSY_WINDOW`] without a
    /// command the thread blocks (until a pending chunk is due) and the next sender wakes it.
    /// A chunk older than the flush interval is closed when the queue runs empty, or within
    /// [`AGE_CHECK_EVERY`] messages.
    fn write_loop(&mut self) -> Result<(), McapError> {
        let mut pending_bytes: u64 = 0;
        let mut pending_since: Option<Instant> = None;
        let mut idle_since: Option<Instant> = None;
        // Messages since the age of the open chunk was last checked (a clock read per message
        // was a tenth of this thread's time).
        let mut unchecked: u32 = 0;
        loop {
            let cmd = match self.rx.try_recv() {
                Ok(cmd) => cmd,
                Err(TryRecvError::Disconnected) => return Ok(()),
                Err(TryRecvError::Empty) => {
                    unchecked = 0;
                    if pending_since.is_some_and(|t0| t0.elapsed() >= self.flush_interval) {
                        self.writer.flush()?;
                        pending_bytes = 0;
                        pending_since = None;
                    }
                    let since = *idle_since.get_or_insert_with(Instant::now);
                    if since.elapsed() < BUSY_WINDOW {
                        std::thread::sleep(POLL_INTERVAL);
                        continue;
                    }
                    match pending_since {
                        None => match self.rx.recv() {
                            Ok(cmd) => cmd,
                            Err(_) => return Ok(()),
                        },
                        Some(t0) => match self.rx.recv_timeout(self.flush_interval.saturating_sub(t0.elapsed())) {
                            Ok(cmd) => cmd,
                            Err(RecvTimeoutError::Timeout) => continue,
                            Err(RecvTimeoutError::Disconnected) => return Ok(()),
                        },
                    }
                }
            };
            idle_since = None;
            match cmd {
                Command::Channel { id, topic, schema_name, schema_data, metadata } => {
                    let schema_id = self.writer.add_schema(schema_name, "ros2msg", schema_data.as_bytes())?;
                    self.writer.add_channel_with_id(id, schema_id, &topic, "cdr", &metadata)?;
                    self.topics.insert(id, topic);
                }
                Command::Message { channel, sequence, log_time, publish_time, data } => {
                    let header = MessageHeader { channel_id: channel, sequence, log_time, publish_time };
                    self.writer.write_to_known_channel(&header, &data)?;
                    pending_bytes += data.len() as u64 + MESSAGE_RECORD_OVERHEAD;
                    let t0 = *pending_since.get_or_insert_with(Instant::now);
                    // If the caller's pool of spare buffers is full, this one is freed.
                    let _ = self.spare.try_send(data);
                    unchecked += 1;
                    let too_old = unchecked >= AGE_CHECK_EVERY && {
                        unchecked = 0;
                        t0.elapsed() >= self.flush_interval
                    };
                    if pending_bytes >= self.chunk_size || too_old {
                        self.writer.flush()?;
                        pending_bytes = 0;
                        pending_since = None;
                    }
                }
                Command::Flush(ack) => {
                    self.writer.flush()?;
                    pending_bytes = 0;
                    pending_since = None;
                    let _ = ack.send(());
                }
            }
        }
    }

    /// Writes the summary, syncs the sink and collects the statistics.
    fn finish(self) -> Result<RecordingStats, McapError> {
        let mut writer = self.writer;
        let summary = writer.finish()?;
        let stats = summary.stats.unwrap_or_default();
        let mut sink = writer.into_inner();
        let bytes = sink.stream_position()?;
        sink.sync()?;
        let topic_message_counts = self
            .topics
            .iter()
            .map(|(id, topic)| {
                let n = stats.channel_message_counts.get(id).copied().unwrap_or(0);
                (topic.clone(), n)
            })
            .collect();
        let has_messages = stats.message_count > 0;
        Ok(RecordingStats {
            path: self.path,
            message_count: stats.message_count,
            topic_message_counts,
            chunk_count: stats.chunk_count,
            attachment_count: stats.attachment_count,
            metadata_count: stats.metadata_count,
            start_ns: has_messages.then_some(stats.message_start_time),
            end_ns: has_messages.then_some(stats.message_end_time),
            bytes,
        })
    }
}

/// The `mats` metadata record.
fn mats_metadata(info: &RecordingInfo) -> Result<BTreeMap<String, String>, RecordError> {
    let mut m = BTreeMap::new();
    m.insert("mats_version".to_string(), info.mats_version.clone());
    m.insert("deck_name".to_string(), info.deck_name.clone());
    m.insert("deck_sha256".to_string(), sha256_hex(info.deck_text.as_bytes()));
    m.insert("command_line".to_string(), shell_join(&info.command_line));
    m.insert("overrides".to_string(), info.overrides.join("\n"));
    m.insert("time_base".to_string(), TIME_BASE.to_string());
    m.insert("epoch".to_string(), info.epoch.to_string());
    m.insert("time_scale".to_string(), format!("{:?}", info.epoch.time_scale));
    for (k, v) in &info.extra_metadata {
        if RESERVED_KEYS.contains(&k.as_str()) {
            return Err(RecordError::ReservedMetadataKey { key: k.clone() });
        }
        m.insert(k.clone(), v.clone());
    }
    Ok(m)
}

/// Lower-case hex SHA-256 of `bytes` (FIPS 180-4).
pub(crate) fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes).iter().map(|b| format!("{b:02x}")).collect()
}

/// Joins argv for a POSIX shell: words of safe characters as they are, others single-quoted.
fn shell_join(args: &[String]) -> String {
    let safe = |c: char| c.is_ascii_alphanumeric() || "-_./=:,+@%".contains(c);
    args.iter()
        .map(
            |a| {
                if !a.is_empty() && a.chars().all(safe) {
                    a.clone()
                } else {
                    format!("'{}'", a.replace('\'', "'\\''"))
                }
            },
        )
        .collect::<Vec<_>>()
        .join(" ")
}

/// Checks an absolute ROS 2 topic name: `/` then `/`-separated tokens of letters, digits and
/// `_`, no token starting with a digit, no empty token.
fn validate_topic(topic: &str) -> Result<(), RecordError> {
    let err = |reason| RecordError::InvalidTopic { topic: topic.to_string(), reason };
    let Some(rest) = topic.strip_prefix('/') else {
        return Err(err("it must start with /"));
    };
    if rest.is_empty() {
        return Err(err("it has no name after /"));
    }
    for token in rest.split('/') {
        if token.is_empty() {
            return Err(err("it has an empty token (// or a trailing /)"));
        }
        if !token.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
            return Err(err("only letters, digits, _ and / are allowed"));
        }
        if token.starts_with(|c: char| c.is_ascii_digit()) {
            return Err(err("a token may not start with a digit"));
        }
    }
    Ok(())
}
