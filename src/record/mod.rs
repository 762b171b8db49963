//! The run recording: an MCAP file in the `ros2` profile that rosbag2 (`ros2 bag play`),
//! Foxglove and the Python `mcap`/`rosbags` readers open, and the reader mats uses for
//! `mats info`, `mats replay` and `mats rerun`.
//!
//! [`Recorder`] writes on its own thread, fed by a bounded channel: `write` encodes the message
//! to CDR in the caller's thread and blocks when the writer falls behind; nothing is dropped.
//! Messages go into chunks (about 1 MiB each by default); each finished chunk is handed to the
//! operating system at once, so a process killed mid-run leaves a file whose completed chunks
//! [`read_messages`] and [`read_info`] still read. A write error (disk full) is reported by the
//! next `write` and by [`Recorder::finish`], which must be called to write the summary; dropping
//! an unfinished recorder finishes it and logs to stderr as a last resort.
//!
//! Contract (see the design notes): schemas `ros2msg` named `pkg/msg/Type` with dependencies
//! appended the rosbag2 way; channels `cdr` with `offered_qos_profiles` metadata; the deck and
//! the overrides attached; a metadata record `mats` with the deck hash, mats version and time
//! base. `log_time` is simulation time in ns since the mission's T = 0; the absolute epoch and
//! its time scale are in the metadata.
//!
//! [`RecorderSink`] (in `sink`, with `encode`) is the run loop's sink that turns print points
//! and phase events into the ROS 2 messages of the contract and records them; `convert` holds
//! the conversions it shares with the ROS 2 publisher; [`compare`] reads recorded runs back and
//! compares them (`mats diff`, `mats rerun`); `guidance` converts guidance commands to and
//! from the wire and answers a re-run from a recording ([`RecordedGuidance`]). Apart from those, this module does not know what
//! the messages mean; it never talks to ROS.

pub mod compare;
mod convert;
mod encode;
mod events;
mod guidance;
mod qos;
mod reader;
mod sink;
mod writer;

#[cfg(test)]
mod tests;

pub use convert::{
    applied_from_event, body_state, earth_orientation, enu_orientation, event_kind, fill_odometry, sim_time_ns,
    topic_token, wire_quaternion, Applied, BodyState, PointSample, StateBuilder, CLOCK_QOS, DEFAULT_NAMESPACE,
    EARTH_FRAME, EVENTS_QOS, LAUNCH_SITE_FRAME, TELEMETRY_QOS, TF_QOS, TF_STATIC_QOS,
};
pub use events::EventMapper;
pub use guidance::{command_from_wire, command_to_wire, RecordedGuidance};
pub use qos::{Durability, History, Qos, Reliability};
pub use reader::{read_info, read_messages, AttachmentInfo, BagInfo, MessageIter, RecordedMessage, TopicInfo};
pub use sink::{RecorderSink, SinkOptions};
pub use writer::{ChannelId, RecordSink, Recorder, RecorderOptions, RecordingInfo, RecordingStats};

use std::path::PathBuf;
use std::sync::Arc;

/// Name of the metadata record mats writes.
pub const METADATA_NAME: &str = "mats";

/// Media type of the deck attachment.
pub const DECK_MEDIA_TYPE: &str = "application/toml";

/// Name of the attachment holding the `--set` overrides, one per line.
pub const OVERRIDES_ATTACHMENT: &str = "overrides.txt";

/// The time base written into the metadata record.
pub const TIME_BASE: &str = "log_time = simulation time in ns since mission T=0";

/// Chunk compression of a recording.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
#[non_exhaustive]
pub enum Compression {
    /// No compression (the default): fastest (benches/record.rs: ~470 k VehicleState
    /// messages/s to a finished file), readable by every MCAP tool.
    #[default]
    None,
    /// LZ4 frames: about half the writer speed, files several times smaller (4.6× on the
    /// synthetic states of the bench; real runs vary).
    Lz4,
    /// Zstandard (single-threaded): slightly slower than LZ4, smaller still.
    Zstd,
}

/// Errors of recording and reading. Each message says what failed at this level; the cause
/// (I/O or MCAP error) is its [`source`](std::error::Error::source), for an error-chain printer.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RecordError {
    /// The recording file could not be created.
    #[error("cannot create recording {path}")]
    Create {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// Writing the recording failed (disk full, I/O error); the recording stops here. The same
    /// error is returned by every later `write` and by `finish`.
    #[error("writing recording {path} failed")]
    Write {
        /// The file.
        path: PathBuf,
        /// What the MCAP writer reported.
        source: Arc<mcap::McapError>,
    },
    /// A message could not be encoded.
    #[error("cannot encode a message for topic {topic}")]
    Encode {
        /// Topic the message was written to.
        topic: String,
        /// The encoding error.
        source: crate::interface::InterfaceError,
    },
    /// The channel id was not made by this recorder.
    #[error("channel id {id} does not belong to this recording ({count} channels)")]
    UnknownChannel {
        /// The id given.
        id: u16,
        /// Channels created so far.
        count: usize,
    },
    /// A message of one type was written to a channel of another.
    #[error("topic {topic} carries {channel_type}, not {message_type}")]
    TypeMismatch {
        /// The topic.
        topic: String,
        /// Type the channel was created with.
        channel_type: &'static str,
        /// Type of the message written.
        message_type: &'static str,
    },
    /// A topic was registered twice with different types or QoS.
    #[error("topic {topic} is already recorded as {existing}; cannot add it again as {requested}")]
    TopicConflict {
        /// The topic.
        topic: String,
        /// Type and QoS it has.
        existing: String,
        /// Type and QoS asked for.
        requested: String,
    },
    /// A topic name is not an absolute ROS 2 name.
    #[error("topic {topic:?} is not a valid absolute ROS 2 topic name: {reason}")]
    InvalidTopic {
        /// The name given.
        topic: String,
        /// What is wrong with it.
        reason: &'static str,
    },
    /// An `extra_metadata` key clashes with one mats writes itself.
    #[error("metadata key {key:?} is reserved for mats itself")]
    ReservedMetadataKey {
        /// The key.
        key: String,
    },
    /// A simulation time that a recording cannot hold: before T = 0 (MCAP log times are
    /// unsigned), not finite, or beyond the i32 seconds of a ROS 2 stamp.
    #[error(
        "simulation time {t_s} s cannot be recorded: log times are ns since T = 0 and must lie in 0 s … 2147483647 s (run with --no-record to fly before T = 0)"
    )]
    SimTime {
        /// The time, s since T = 0.
        t_s: f64,
    },
    /// A recorded message could not be decoded as the type its schema names.
    #[error("{path}: message on {topic} at log time {log_time_ns} ns cannot be decoded")]
    Decode {
        /// The file.
        path: PathBuf,
        /// Topic of the message.
        topic: String,
        /// Its log time, ns since T = 0.
        log_time_ns: u64,
        /// The decoding error.
        source: crate::interface::InterfaceError,
    },
    /// More channels than MCAP ids (65535).
    #[error("a recording holds at most 65535 channels")]
    TooManyChannels,
    /// The writer thread panicked (a bug); the file may lack its summary.
    #[error("the writer thread of recording {path} panicked; the file may be incomplete")]
    WorkerPanicked {
        /// The file.
        path: PathBuf,
    },
    /// The recording file could not be opened for reading.
    #[error("cannot read recording {path}")]
    Open {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The file could not be read as MCAP from its start.
    #[error("{path} is not a readable MCAP file")]
    NotMcap {
        /// The file.
        path: PathBuf,
        /// What the reader reported.
        source: mcap::McapError,
    },
    /// Reading stopped inside the file: the rest is cut off (a recording killed mid-run) or
    /// damaged. Every message before this point was read.
    #[error("{path}: reading stopped after {messages} messages; the rest is cut off or damaged")]
    Truncated {
        /// The file.
        path: PathBuf,
        /// Messages read before the stop.
        messages: u64,
        /// What the reader reported.
        source: mcap::McapError,
    },
}
