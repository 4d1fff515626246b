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
        refused(&bytes, "other", 3, "holds a 'probe' state");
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

// Transitional: the hand-written layout the SPH state still uses until it serialises itself.
/// Appends little-endian values.
#[derive(Default)]
pub struct Writer(pub Vec<u8>);

impl Writer {
    /// A u8.
    pub fn u8(&mut self, v: u8) {
        self.0.push(v);
    }
    /// A u32.
    pub fn u32(&mut self, v: u32) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    /// A u64.
    pub fn u64(&mut self, v: u64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    /// An f64.
    pub fn f64(&mut self, v: f64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    /// A length-prefixed slice of f64.
    pub fn f64s(&mut self, v: &[f64]) {
        self.u64(v.len() as u64);
        for x in v {
            self.f64(*x);
        }
    }
}

/// Reads what [`Writer`] wrote; running past the end is an error, never a panic.
pub struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    /// A reader over `bytes`.
    pub fn new(bytes: &'a [u8]) -> Self {
        Reader { bytes, at: 0 }
    }

    /// The next `n` bytes.
    pub fn take(&mut self, n: usize) -> Result<&'a [u8]> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.bytes.len()).ok_or_else(|| {
            Error::InvalidArgument(format!(
                "state truncated: {n} bytes wanted at offset {}",
                self.at
            ))
        })?;
        let out = &self.bytes[self.at..end];
        self.at = end;
        Ok(out)
    }

    /// Everything not read yet.
    pub fn rest(&mut self) -> &'a [u8] {
        let out = &self.bytes[self.at..];
        self.at = self.bytes.len();
        out
    }

    /// A u8.
    pub fn u8(&mut self) -> Result<u8> {
        Ok(self.take(1)?[0])
    }
    /// A u32.
    pub fn u32(&mut self) -> Result<u32> {
        Ok(u32::from_le_bytes(self.take(4)?.try_into().expect("4 bytes")))
    }
    /// A u64.
    pub fn u64(&mut self) -> Result<u64> {
        Ok(u64::from_le_bytes(self.take(8)?.try_into().expect("8 bytes")))
    }
    /// An f64.
    pub fn f64(&mut self) -> Result<f64> {
        Ok(f64::from_le_bytes(self.take(8)?.try_into().expect("8 bytes")))
    }
    /// A length-prefixed slice of f64, at most `max` long.
    pub fn f64s(&mut self, max: usize) -> Result<Vec<f64>> {
        let n = self.u64()? as usize;
        if n > max {
            return Err(Error::InvalidArgument(format!("state array of {n} values exceeds {max}")));
        }
        (0..n).map(|_| self.f64()).collect()
    }
    /// Whether everything was read.
    pub fn is_done(&self) -> bool {
        self.at == self.bytes.len()
    }
}
