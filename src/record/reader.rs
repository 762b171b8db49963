//! Reading recordings back: a linear pass over the data section that needs no summary, so a
//! file cut short by a crash yields every record before the cut.

use super::{RecordError, DECK_MEDIA_TYPE, METADATA_NAME};
use mcap::records::Record;
use mcap::sans_io::linear_reader::{LinearReadEvent, LinearReader};
use mcap::sans_io::LinearReaderOptions;
use mcap::McapError;
use std::collections::{BTreeMap, HashMap};
use std::fs::File;
use std::io::{self, BufReader, Read, Seek, SeekFrom};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// One recorded topic.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TopicInfo {
    /// MCAP channel id.
    pub channel_id: u16,
    /// Topic name, e.g. `/mats/stage1/state`.
    pub topic: String,
    /// Schema (ROS type) name, e.g. `mats_msgs/msg/VehicleState`; empty without schema.
    pub type_name: String,
    /// Schema encoding, `ros2msg` for mats recordings.
    pub schema_encoding: String,
    /// Message encoding, `cdr` for mats recordings.
    pub message_encoding: String,
    /// Messages read on this topic.
    pub message_count: u64,
    /// The channel's `offered_qos_profiles` metadata, if present.
    pub offered_qos_profiles: Option<String>,
}

/// One attachment.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct AttachmentInfo {
    /// Attachment name (the deck's file name for the deck).
    pub name: String,
    /// Media type, e.g. `application/toml`.
    pub media_type: String,
    /// Log time, ns since T = 0.
    pub log_time_ns: u64,
    /// Content.
    pub data: Vec<u8>,
}

/// What a recording holds, as found by reading it from the start.
#[derive(Debug)]
pub struct BagInfo {
    /// The file.
    pub path: PathBuf,
    /// Header profile (`ros2`).
    pub profile: String,
    /// Header library (the writer's name and version).
    pub library: String,
    /// Topics in channel-id order.
    pub topics: Vec<TopicInfo>,
    /// Messages read.
    pub message_count: u64,
    /// Earliest log time, ns since T = 0 (None without messages).
    pub start_ns: Option<u64>,
    /// Latest log time, ns since T = 0 (None without messages).
    pub end_ns: Option<u64>,
    /// Attachments in file order.
    pub attachments: Vec<AttachmentInfo>,
    /// Metadata records in file order: (name, key → value).
    pub metadata: Vec<(String, BTreeMap<String, String>)>,
    /// Whether the file was finished: data-end record present and closing magic in place.
    pub finalized: bool,
    /// Why reading stopped before the end of the data section, for a file cut short by a
    /// crash or damaged; everything above was read before that point.
    pub stopped_early: Option<RecordError>,
}

impl BagInfo {
    /// End minus start log time, ns (0 without messages).
    pub fn duration_ns(&self) -> u64 {
        match (self.start_ns, self.end_ns) {
            (Some(a), Some(b)) => b.saturating_sub(a),
            _ => 0,
        }
    }

    /// The deck attachment (first attachment of media type `application/toml`).
    pub fn deck(&self) -> Option<&AttachmentInfo> {
        self.attachments.iter().find(|a| a.media_type == DECK_MEDIA_TYPE)
    }

    /// The `mats` metadata record.
    pub fn mats_metadata(&self) -> Option<&BTreeMap<String, String>> {
        self.metadata.iter().find(|(name, _)| name == METADATA_NAME).map(|(_, m)| m)
    }
}

/// Opens `path` and checks that it starts with the MCAP magic.
fn open_mcap(path: &Path) -> Result<File, RecordError> {
    let open_err = |source| RecordError::Open { path: path.to_path_buf(), source };
    let mut file = File::open(path).map_err(open_err)?;
    let mut magic = [0u8; 8];
    match file.read_exact(&mut magic) {
        Ok(()) if magic == mcap::MAGIC => {}
        Ok(()) => return Err(RecordError::NotMcap { path: path.to_path_buf(), source: McapError::BadMagic }),
        Err(e) if e.kind() == io::ErrorKind::UnexpectedEof => {
            return Err(RecordError::NotMcap { path: path.to_path_buf(), source: McapError::UnexpectedEof })
        }
        Err(e) => return Err(open_err(e)),
    }
    file.seek(SeekFrom::Start(0)).map_err(open_err)?;
    Ok(file)
}

/// Whether the file ends with the MCAP magic.
fn ends_with_magic(file: &mut File) -> io::Result<bool> {
    let len = file.seek(SeekFrom::End(0))?;
    if len < 16 {
        return Ok(false);
    }
    file.seek(SeekFrom::End(-8))?;
    let mut tail = [0u8; 8];
    file.read_exact(&mut tail)?;
    Ok(tail == mcap::MAGIC)
}

#[derive(Default)]
struct InfoBuilder {
    profile: String,
    library: String,
    schemas: HashMap<u16, (String, String)>,
    channels: BTreeMap<u16, TopicInfo>,
    counts: HashMap<u16, u64>,
    message_count: u64,
    bounds: Option<(u64, u64)>,
    attachments: Vec<AttachmentInfo>,
    metadata: Vec<(String, BTreeMap<String, String>)>,
    data_end: bool,
}

impl InfoBuilder {
    fn add(&mut self, record: Record<'_>) {
        match record {
            Record::Header(h) => {
                self.profile = h.profile;
                self.library = h.library;
            }
            Record::Schema { header, .. } => {
                self.schemas.entry(header.id).or_insert((header.name, header.encoding));
            }
            Record::Channel(c) => {
                let (type_name, schema_encoding) = self.schemas.get(&c.schema_id).cloned().unwrap_or_default();
                self.channels.entry(c.id).or_insert(TopicInfo {
                    channel_id: c.id,
                    topic: c.topic,
                    type_name,
                    schema_encoding,
                    message_encoding: c.message_encoding,
                    message_count: 0,
                    offered_qos_profiles: c.metadata.get("offered_qos_profiles").cloned(),
                });
            }
            Record::Message { header, .. } => {
                *self.counts.entry(header.channel_id).or_insert(0) += 1;
                self.message_count += 1;
                let t = header.log_time;
                self.bounds = Some(match self.bounds {
                    None => (t, t),
                    Some((a, b)) => (a.min(t), b.max(t)),
                });
            }
            Record::Attachment { header, data, .. } => self.attachments.push(AttachmentInfo {
                name: header.name,
                media_type: header.media_type,
                log_time_ns: header.log_time,
                data: data.into_owned(),
            }),
            Record::Metadata(m) => self.metadata.push((m.name, m.metadata)),
            Record::DataEnd(_) => self.data_end = true,
            _ => {}
        }
    }
}

/// Reads a recording from its start, without its summary: topics, types, message counts,
/// time span, attachments and metadata. A file cut short is not an error: what precedes the
/// cut is returned, with `finalized = false` and the reason in `stopped_early`.
pub fn read_info(path: impl AsRef<Path>) -> Result<BagInfo, RecordError> {
    let path = path.as_ref();
    let mut file = open_mcap(path)?;
    let mut reader = LinearReader::new_with_options(LinearReaderOptions::default().with_skip_end_magic(true));
    let mut b = InfoBuilder::default();
    let mut stop: Option<McapError> = None;
    while let Some(event) = reader.next_event() {
        match event {
            Ok(LinearReadEvent::ReadRequest(need)) => {
                let n = read_retrying(&mut file, reader.insert(need))
                    .map_err(|source| RecordError::Open { path: path.to_path_buf(), source })?;
                reader.notify_read(n);
            }
            Ok(LinearReadEvent::Record { opcode, data }) => match mcap::parse_record(opcode, data) {
                Ok(record) => b.add(record),
                Err(e) => {
                    stop = Some(e);
                    break;
                }
            },
            Err(e) => {
                stop = Some(e);
                break;
            }
        }
    }
    let magic_at_end =
        ends_with_magic(&mut file).map_err(|source| RecordError::Open { path: path.to_path_buf(), source })?;
    let topics = b
        .channels
        .into_values()
        .map(|mut t| {
            t.message_count = b.counts.get(&t.channel_id).copied().unwrap_or(0);
            t
        })
        .collect();
    Ok(BagInfo {
        path: path.to_path_buf(),
        profile: b.profile,
        library: b.library,
        topics,
        message_count: b.message_count,
        start_ns: b.bounds.map(|(a, _)| a),
        end_ns: b.bounds.map(|(_, z)| z),
        attachments: b.attachments,
        metadata: b.metadata,
        finalized: b.data_end && stop.is_none() && magic_at_end,
        stopped_early: stop.map(|source| RecordError::Truncated {
            path: path.to_path_buf(),
            messages: b.message_count,
            source,
        }),
    })
}

fn read_retrying(file: &mut File, buf: &mut [u8]) -> io::Result<usize> {
    loop {
        match file.read(buf) {
            Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
            other => return other,
        }
    }
}

/// One recorded message.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RecordedMessage {
    /// Topic name.
    pub topic: Arc<str>,
    /// ROS type name of the schema, e.g. `mats_msgs/msg/VehicleState`.
    pub type_name: Arc<str>,
    /// Log time, ns since T = 0.
    pub log_time_ns: u64,
    /// Publish time, ns since T = 0.
    pub publish_time_ns: u64,
    /// Per-channel sequence number.
    pub sequence: u32,
    /// The CDR payload (encapsulation header included); decode with
    /// [`decode_cdr`](crate::interface::decode_cdr).
    pub data: Vec<u8>,
}

/// Iterator over the messages of a recording in file order, from [`read_messages`].
pub struct MessageIter {
    path: PathBuf,
    inner: mcap::io::MessageReader<BufReader<File>>,
    names: HashMap<u16, (Arc<str>, Arc<str>)>,
    count: u64,
}

impl Iterator for MessageIter {
    type Item = Result<RecordedMessage, RecordError>;

    fn next(&mut self) -> Option<Self::Item> {
        match self.inner.next()? {
            Ok(m) => {
                self.count += 1;
                let (topic, type_name) = self
                    .names
                    .entry(m.channel.id)
                    .or_insert_with(|| {
                        let ty = m.channel.schema.as_ref().map_or("", |s| s.name.as_str());
                        (Arc::from(m.channel.topic.as_str()), Arc::from(ty))
                    })
                    .clone();
                Some(Ok(RecordedMessage {
                    topic,
                    type_name,
                    log_time_ns: m.log_time,
                    publish_time_ns: m.publish_time,
                    sequence: m.sequence,
                    data: m.data.into_owned(),
                }))
            }
            Err(source) => Some(Err(RecordError::Truncated { path: self.path.clone(), messages: self.count, source })),
        }
    }
}

/// The messages of a recording in file order (log-time order for mats recordings), read
/// without the summary. For a file cut short by a crash, every message in the completed part
/// is yielded, then one `Err(RecordError::Truncated { .. })`, then the iterator ends.
pub fn read_messages(path: impl AsRef<Path>) -> Result<MessageIter, RecordError> {
    let path = path.as_ref();
    let file = open_mcap(path)?;
    let inner = mcap::io::MessageReader::new_with_options(
        BufReader::with_capacity(256 * 1024, file),
        LinearReaderOptions::default().with_skip_end_magic(true),
    );
    Ok(MessageIter { path: path.to_path_buf(), inner, names: HashMap::new(), count: 0 })
}
