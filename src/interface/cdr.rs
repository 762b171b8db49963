//! CDR encoding of messages as ROS 2 puts them on the wire and rosbag2 in a bag: a 4-byte
//! encapsulation header (`00 01 00 00`: plain CDR, little-endian) followed by the CDR body,
//! whose alignment counts from the end of the header.

use super::{InterfaceError, RosMessage};
use byteorder::{BigEndian, LittleEndian};

/// Encapsulation header of a little-endian plain-CDR payload.
pub const CDR_LE_HEADER: [u8; 4] = [0x00, 0x01, 0x00, 0x00];

/// Clears `out` and writes the CDR payload of `msg` (header + body) into it. Reuses the
/// buffer's capacity, so a warm buffer does not allocate.
pub fn encode_cdr_into<T: RosMessage>(msg: &T, out: &mut Vec<u8>) -> Result<(), InterfaceError> {
    out.clear();
    out.extend_from_slice(&CDR_LE_HEADER);
    cdr_encoding::to_writer::<T, LittleEndian, _>(&mut *out, msg)
        .map_err(|source| InterfaceError::Encode { type_name: T::SCHEMA.name, source })
}

/// The CDR payload of `msg` (header + body) in a new buffer.
pub fn encode_cdr<T: RosMessage>(msg: &T) -> Result<Vec<u8>, InterfaceError> {
    let mut out = Vec::with_capacity(256);
    encode_cdr_into(msg, &mut out)?;
    Ok(out)
}

/// Decodes a CDR payload (header + body, either byte order). Trailing bytes after the message,
/// such as the padding some middlewares add up to a multiple of 4, are ignored.
pub fn decode_cdr<T: RosMessage>(payload: &[u8]) -> Result<T, InterfaceError> {
    if payload.len() < 4 {
        return Err(InterfaceError::TooShort { len: payload.len() });
    }
    let body = &payload[4..];
    let decoded = match (payload[0], payload[1]) {
        (0x00, 0x01) => cdr_encoding::from_bytes::<T, LittleEndian>(body),
        (0x00, 0x00) => cdr_encoding::from_bytes::<T, BigEndian>(body),
        (a, b) => return Err(InterfaceError::UnsupportedEncapsulation(a, b)),
    };
    decoded.map(|(msg, _consumed)| msg).map_err(|source| InterfaceError::Decode {
        type_name: T::SCHEMA.name,
        len: payload.len(),
        source,
    })
}
