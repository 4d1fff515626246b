//! Saved states that must survive serialisation across processes (L-box runs, FMU states):
//! one format for every layer. A state is a serde value encoded with postcard, wrapped in an
//! envelope that names what it is and which format version wrote it, and closed by a CRC-32
//! of everything before it:
//!
//! ```text
//! "SCCSTATE" | kind (postcard string) | version (postcard varint) | payload | CRC-32 (LE)
//! ```
//!
//! A flipped bit anywhere, a truncation, a state of another kind or of another format
//! version is refused with a message saying which; decoding never panics (postcard bounds
//! every length by the bytes present). The payload's own fields are checked by the owner
//! after decoding (a state that decodes may still hold values no run could reach).

use crate::{Error, Result};
use serde::Serialize;
use serde::de::DeserializeOwned;

const MAGIC: &[u8; 8] = b"SCCSTATE";

/// What the envelope carries before the payload.
#[derive(Serialize, serde::Deserialize)]
struct Header<'a> {
    kind: &'a str,
    version: u32,
}

/// `value` as self-contained bytes of `kind` (e.g. "lbox-run") at format `version`.
pub fn encode<T: Serialize>(kind: &str, version: u32, value: &T) -> Vec<u8> {
    let mut out = MAGIC.to_vec();
    // Encoding into a Vec fails only for types serde cannot express in postcard (maps with
    // unknown length, ...), which no state type holds: a failure is a bug of the type.
    out = postcard::to_extend(&Header { kind, version }, out).expect("state header encodes");
    out = postcard::to_extend(value, out).expect("state types encode to postcard");
    let crc = crc32fast::hash(&out);
    out.extend_from_slice(&crc.to_le_bytes());
    out
}

/// The value of `kind` and `version` that [`encode`] wrote, or why the bytes are refused.
pub fn decode<T: DeserializeOwned>(kind: &str, version: u32, bytes: &[u8]) -> Result<T> {
    let bad = |why: String| Err(Error::InvalidArgument(format!("{kind} state: {why}")));
    if bytes.len() < MAGIC.len() + 4 || &bytes[..MAGIC.len()] != MAGIC {
        return bad("not a libscc state (no SCCSTATE header)".into());
    }
    let (body, crc) = bytes.split_at(bytes.len() - 4);
    if crc32fast::hash(body).to_le_bytes() != crc {
        return bad("checksum mismatch: the bytes are corrupted or truncated".into());
    }
    let Ok((header, payload)) = postcard::take_from_bytes::<Header>(&body[MAGIC.len()..]) else {
        return bad("the header does not decode".into());
    };
    if header.kind != kind {
        return bad(format!("the bytes hold a '{}' state", header.kind));
    }
    if header.version != version {
        return bad(format!(
            "format version {}, this library reads version {version}",
            header.version
        ));
    }
    match postcard::take_from_bytes::<T>(payload) {
        Ok((value, [])) => Ok(value),
        Ok((_, rest)) => bad(format!("{} bytes after the state", rest.len())),
        Err(e) => bad(format!("the payload does not decode ({e})")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, PartialEq, Serialize, serde::Deserialize)]
    struct Probe {
        time: f64,
        values: Vec<f64>,
        flag: bool,
    }

    #[test]
    fn a_state_round_trips_and_every_corruption_is_refused_by_name() {
        let probe = Probe { time: 0.25, values: vec![1.0, -2.5, f64::MIN_POSITIVE], flag: true };
        let bytes = encode("probe", 3, &probe);
        assert_eq!(decode::<Probe>("probe", 3, &bytes).unwrap(), probe);
        let refused = |bytes: &[u8], kind: &str, version: u32, why: &str| {
            let e = decode::<Probe>(kind, version, bytes).unwrap_err().to_string();
            assert!(e.contains(why), "{e} should say {why}");
        };
        refused(&bytes, "probe", 2, "format version 3");
        refused(&bytes, "other", 3, "hold a 'probe' state");
        refused(&bytes[..bytes.len() - 1], "probe", 3, "checksum");
        refused(b"nonsense", "probe", 3, "not a libscc state");
        for i in 0..bytes.len() {
            let mut flipped = bytes.clone();
            flipped[i] ^= 0x10;
            assert!(decode::<Probe>("probe", 3, &flipped).is_err(), "flip at byte {i} accepted");
        }
        // Valid envelope, wrong payload type: refused, not misread.
        let other = encode("probe", 3, &(1u8, 2u8));
        refused(&other, "probe", 3, "does not decode");
    }
}
