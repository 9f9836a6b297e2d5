//! Message <-> frame: postcard body inside the E2E header, padded to a CAN FD size.
//!
//! Every kind has one frame length ([`crate::layout::frame_len`]): header + its longest
//! body, rounded up to a CAN FD size; a shorter body (only a manual command's axes demand)
//! is zero-padded to it. [`decode`] accepts a frame only when every one of these holds, in
//! this order, and says which one failed otherwise:
//!
//! 1. the CAN ID is in the table ([`DecodeError::UnknownId`]);
//! 2. the length is the kind's frame length ([`DecodeError::BadLength`]);
//! 3. the CRC over counter, body, padding, data ID and length matches ([`DecodeError::Crc`]);
//! 4. the bytes after the header start with a postcard body of the ID's type
//!    ([`DecodeError::Body`]);
//! 5. every byte after the body is zero ([`DecodeError::BadPadding`]);
//! 6. the body is the one postcard would write for the decoded value: no over-long enum
//!    index ([`DecodeError::NonCanonical`]);
//! 7. a heartbeat names the node of its CAN ID ([`DecodeError::NodeMismatch`]).
//!
//! So a message has exactly one valid frame per counter value. Decoding never panics and
//! never allocates, whatever the bytes.

use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::e2e::{self, E2eError, HEADER_LEN, MAX_BODY_LEN};
use crate::id::{MessageKind, Stream};
use crate::layout::frame_len;
use crate::message::Message;
use auv_bus::Frame;
use auv_bus::dlc::MAX_FRAME_LEN;

/// A frame that passed every check.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Decoded {
    /// The message.
    pub message: Message,
    /// The stream it came on (from the CAN ID).
    pub stream: Stream,
    /// Its E2E sequence counter, for the receiver's [`crate::StreamMonitor`].
    pub counter: u8,
}

/// Why a frame was rejected.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[non_exhaustive]
pub enum DecodeError {
    /// The CAN ID is not in the protocol's table.
    UnknownId(u16),
    /// Length not the one frame length of the ID's kind.
    BadLength,
    /// A byte after the body is not zero.
    BadPadding,
    /// The E2E CRC does not match (corruption, or a frame of another stream).
    Crc,
    /// The body is not a valid postcard encoding of the ID's message type.
    Body(BodyError),
    /// The body decodes but is not the canonical encoding of its value.
    NonCanonical,
    /// A heartbeat's node field differs from the node of its CAN ID.
    NodeMismatch,
}

impl core::fmt::Display for DecodeError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::UnknownId(id) => write!(f, "unknown CAN ID {id:#05x}"),
            Self::BadLength => f.write_str("bad length"),
            Self::BadPadding => f.write_str("non-zero padding"),
            Self::Crc => f.write_str("CRC mismatch"),
            Self::Body(error) => write!(f, "bad body: {error}"),
            Self::NonCanonical => f.write_str("non-canonical body encoding"),
            Self::NodeMismatch => f.write_str("heartbeat node differs from its CAN ID's"),
        }
    }
}

impl core::error::Error for DecodeError {}

/// What was wrong with a postcard body.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[non_exhaustive]
pub enum BodyError {
    /// The frame ended inside the body.
    Truncated,
    /// An enum index ran too long as a varint, or overflowed.
    BadVarint,
    /// A value outside its type: unknown enum variant, node ID above 127, bad bool.
    BadValue,
    /// Any other postcard error.
    Malformed,
}

impl core::fmt::Display for BodyError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Truncated => f.write_str("truncated"),
            Self::BadVarint => f.write_str("bad varint"),
            Self::BadValue => f.write_str("value outside its type"),
            Self::Malformed => f.write_str("malformed"),
        }
    }
}

impl core::error::Error for BodyError {}

/// Why a message could not be encoded (cannot happen for this crate's messages: every one
/// is checked at compile time to fit a frame; kept so that callers need not trust that).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[non_exhaustive]
pub enum EncodeError {
    /// postcard refused to serialize the body.
    Body,
    /// Header + body exceed 64 bytes.
    TooLong,
}

impl core::fmt::Display for EncodeError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Body => f.write_str("the body could not be serialized"),
            Self::TooLong => f.write_str("header and body exceed 64 bytes"),
        }
    }
}

impl core::error::Error for EncodeError {}

/// Encodes `message` with sequence counter `counter` into one protected, padded frame.
///
/// # Errors
/// See [`EncodeError`]; not reachable for this crate's message types.
pub fn encode(message: &Message, counter: u8) -> Result<Frame, EncodeError> {
    let stream = message.stream();
    let mut buffer = [0u8; MAX_FRAME_LEN];
    let body = buffer.get_mut(HEADER_LEN..).ok_or(EncodeError::TooLong)?;
    let body_len = match message {
        Message::Actuator(m) => write_body(m, body),
        Message::Sensor(m) => write_body(m, body),
        Message::ModeRequest(m) => write_body(m, body),
        Message::ManualCommand(m) => write_body(m, body),
        Message::Setpoint(m) => write_body(m, body),
        Message::Status(m) => write_body(m, body),
        Message::ParamSet(m) => write_body(m, body),
        Message::ParamAck(m) => write_body(m, body),
        Message::ParamGet(m) => write_body(m, body),
        Message::Heartbeat(m) => write_body(m, body),
    }?;
    let len = frame_len(message.kind());
    if HEADER_LEN.saturating_add(body_len) > len {
        return Err(EncodeError::TooLong);
    }
    let frame = buffer.get_mut(..len).ok_or(EncodeError::TooLong)?;
    e2e::protect(stream.data_id(), counter, frame).map_err(|_| EncodeError::TooLong)?;
    Frame::new(stream.can_id(), frame).ok_or(EncodeError::TooLong)
}

/// Decodes one received frame (`id`: its CAN ID, `bytes`: its payload), checking everything
/// listed in the module documentation.
///
/// # Errors
/// The first check that failed, as a [`DecodeError`].
pub fn decode(id: u16, bytes: &[u8]) -> Result<Decoded, DecodeError> {
    let stream = Stream::from_can_id(id).ok_or(DecodeError::UnknownId(id))?;
    if bytes.len() != frame_len(stream.kind) {
        return Err(DecodeError::BadLength);
    }
    let counter = e2e::check(stream.data_id(), bytes).map_err(|error| match error {
        E2eError::Crc => DecodeError::Crc,
        _ => DecodeError::BadLength,
    })?;
    let after_header = bytes.get(HEADER_LEN..).ok_or(DecodeError::BadLength)?;
    let message = match stream.kind {
        MessageKind::Actuator => read_body(after_header).map(Message::Actuator),
        MessageKind::Sensor => read_body(after_header).map(Message::Sensor),
        MessageKind::ModeRequest => read_body(after_header).map(Message::ModeRequest),
        MessageKind::ManualCommand => read_body(after_header).map(Message::ManualCommand),
        MessageKind::Setpoint => read_body(after_header).map(Message::Setpoint),
        MessageKind::Status => read_body(after_header).map(Message::Status),
        MessageKind::ParamSet => read_body(after_header).map(Message::ParamSet),
        MessageKind::ParamAck => read_body(after_header).map(Message::ParamAck),
        MessageKind::ParamGet => read_body(after_header).map(Message::ParamGet),
        MessageKind::Heartbeat => read_body(after_header).map(Message::Heartbeat),
    }?;
    if let Message::Heartbeat(heartbeat) = message
        && Some(heartbeat.node) != stream.node
    {
        return Err(DecodeError::NodeMismatch);
    }
    Ok(Decoded {
        message,
        stream,
        counter,
    })
}

fn write_body<T: Serialize>(value: &T, out: &mut [u8]) -> Result<usize, EncodeError> {
    postcard::to_slice(value, out)
        .map(|used| used.len())
        .map_err(|_| EncodeError::Body)
}

/// Parses a `T` from the start of `bytes`, requires the rest to be zero padding and the
/// body to be canonical.
fn read_body<T: Serialize + DeserializeOwned>(bytes: &[u8]) -> Result<T, DecodeError> {
    let (value, rest) = postcard::take_from_bytes::<T>(bytes)
        .map_err(|error| DecodeError::Body(body_error(&error)))?;
    if rest.iter().any(|&byte| byte != 0) {
        return Err(DecodeError::BadPadding);
    }
    let body_len = bytes
        .len()
        .checked_sub(rest.len())
        .ok_or(DecodeError::BadLength)?;
    let mut scratch = [0u8; MAX_BODY_LEN];
    let canonical =
        postcard::to_slice(&value, &mut scratch).map_err(|_| DecodeError::NonCanonical)?;
    if bytes.get(..body_len) != Some(&*canonical) {
        return Err(DecodeError::NonCanonical);
    }
    Ok(value)
}

fn body_error(error: &postcard::Error) -> BodyError {
    match error {
        postcard::Error::DeserializeUnexpectedEnd => BodyError::Truncated,
        postcard::Error::DeserializeBadVarint => BodyError::BadVarint,
        postcard::Error::DeserializeBadEnum
        | postcard::Error::DeserializeBadBool
        | postcard::Error::DeserializeBadOption
        | postcard::Error::SerdeDeCustom => BodyError::BadValue,
        _ => BodyError::Malformed,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_error_says_what_went_wrong() {
        let cases: [(String, &str); 13] = [
            (
                DecodeError::UnknownId(0x123).to_string(),
                "unknown CAN ID 0x123",
            ),
            (DecodeError::BadLength.to_string(), "bad length"),
            (DecodeError::BadPadding.to_string(), "non-zero padding"),
            (DecodeError::Crc.to_string(), "CRC mismatch"),
            (
                DecodeError::Body(BodyError::BadVarint).to_string(),
                "bad body: bad varint",
            ),
            (
                DecodeError::NonCanonical.to_string(),
                "non-canonical body encoding",
            ),
            (
                DecodeError::NodeMismatch.to_string(),
                "heartbeat node differs from its CAN ID's",
            ),
            (BodyError::Truncated.to_string(), "truncated"),
            (BodyError::BadValue.to_string(), "value outside its type"),
            (BodyError::Malformed.to_string(), "malformed"),
            (
                EncodeError::Body.to_string(),
                "the body could not be serialized",
            ),
            (
                EncodeError::TooLong.to_string(),
                "header and body exceed 64 bytes",
            ),
            (E2eError::Crc.to_string(), "CRC mismatch"),
        ];
        for (shown, expected) in cases {
            assert_eq!(shown, expected);
        }
        assert!(E2eError::BadLength.to_string().starts_with("bad length"));
    }

    #[test]
    fn postcard_errors_map_to_the_body_error_kinds() {
        use postcard::Error;
        assert_eq!(
            body_error(&Error::DeserializeUnexpectedEnd),
            BodyError::Truncated
        );
        assert_eq!(
            body_error(&Error::DeserializeBadVarint),
            BodyError::BadVarint
        );
        for value in [
            Error::DeserializeBadEnum,
            Error::DeserializeBadBool,
            Error::DeserializeBadOption,
            Error::SerdeDeCustom,
        ] {
            assert_eq!(body_error(&value), BodyError::BadValue, "{value:?}");
        }
        assert_eq!(body_error(&Error::DeserializeBadUtf8), BodyError::Malformed);
    }
}
