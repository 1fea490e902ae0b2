//! CDR as ROS 2 puts it on the wire: the 4-byte encapsulation header `00 01 00 00` (plain CDR,
//! little-endian), then the fields in declaration order, each primitive aligned to its own size
//! counted from the first byte after the header. A string is a `u32` length that counts its
//! terminating NUL, the bytes, the NUL; a sequence is a `u32` count, then its elements; a
//! fixed-size array is its elements only.
//!
//! The reader is bounded: every length is checked against what is left of the payload and
//! against the caller's limit before anything is allocated, so a truncated, malformed or hostile
//! payload is a [`CdrError`] naming the byte offset, never a panic or a huge allocation.

/// The encapsulation header of a little-endian plain-CDR payload.
pub const HEADER_LE: [u8; 4] = [0x00, 0x01, 0x00, 0x00];

/// Bytes of padding a sender may leave after the last field (alignment of the whole payload to
/// 4 bytes, as some serialisers do); more than this is an error.
pub const MAX_TRAILING: usize = 3;

/// Why a payload could not be decoded; `offset` counts from the first byte of the payload
/// (the header included).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum CdrError {
    #[error("the payload is {len} bytes, shorter than the 4-byte CDR encapsulation header")]
    NoHeader { len: usize },
    #[error(
        "the encapsulation header is {got:02x?}: only little-endian plain CDR (00 01) is accepted"
    )]
    Encapsulation { got: [u8; 2] },
    #[error("truncated at byte {offset}: {what} needs {need} bytes, {left} left")]
    Truncated {
        offset: usize,
        what: &'static str,
        need: usize,
        left: usize,
    },
    #[error("at byte {offset}: {what} has {len} elements, more than the {max} accepted")]
    TooLong {
        offset: usize,
        what: &'static str,
        len: usize,
        max: usize,
    },
    #[error("at byte {offset}: {what} is not a valid string ({why})")]
    BadString {
        offset: usize,
        what: &'static str,
        why: &'static str,
    },
    #[error("at byte {offset}: {what} is {value}, a boolean must be 0 or 1")]
    BadBool {
        offset: usize,
        what: &'static str,
        value: u8,
    },
    #[error("{extra} bytes follow the message's last field (at most {MAX_TRAILING} of padding)")]
    Trailing { extra: usize },
}

/// Writes one message into a caller's buffer (reused from message to message, so that encoding
/// allocates nothing once the buffer has grown to the largest message).
pub struct Writer<'a> {
    out: &'a mut Vec<u8>,
}

impl<'a> Writer<'a> {
    /// Clears `out` and writes the encapsulation header.
    pub fn new(out: &'a mut Vec<u8>) -> Self {
        out.clear();
        out.extend_from_slice(&HEADER_LE);
        Writer { out }
    }

    fn align(&mut self, n: usize) {
        let pos = self.out.len() - HEADER_LE.len();
        let pad = (n - pos % n) % n;
        self.out.extend(std::iter::repeat_n(0u8, pad));
    }

    pub fn u8(&mut self, v: u8) {
        self.out.push(v);
    }
    pub fn i8(&mut self, v: i8) {
        self.out.push(v as u8);
    }
    pub fn bool(&mut self, v: bool) {
        self.out.push(u8::from(v));
    }
    pub fn u16(&mut self, v: u16) {
        self.align(2);
        self.out.extend_from_slice(&v.to_le_bytes());
    }
    pub fn i32(&mut self, v: i32) {
        self.align(4);
        self.out.extend_from_slice(&v.to_le_bytes());
    }
    pub fn u32(&mut self, v: u32) {
        self.align(4);
        self.out.extend_from_slice(&v.to_le_bytes());
    }
    pub fn f32(&mut self, v: f32) {
        self.align(4);
        self.out.extend_from_slice(&v.to_le_bytes());
    }
    pub fn f64(&mut self, v: f64) {
        self.align(8);
        self.out.extend_from_slice(&v.to_le_bytes());
    }
    /// A string: its length with the NUL, its bytes, the NUL. A NUL inside `s` would make a
    /// payload every reader refuses: names are checked where they are made (the vehicle file).
    pub fn string(&mut self, s: &str) {
        self.u32(s.len() as u32 + 1);
        self.out.extend_from_slice(s.as_bytes());
        self.out.push(0);
    }
    /// A sequence's element count.
    pub fn count(&mut self, n: usize) {
        self.u32(n as u32);
    }
    pub fn f64_array(&mut self, a: &[f64]) {
        for &v in a {
            self.f64(v);
        }
    }
}

/// Reads one message from a payload, checking every length.
pub struct Reader<'a> {
    buf: &'a [u8],
    pos: usize,
}

impl<'a> Reader<'a> {
    /// Checks the encapsulation header; the reader then stands on the first field.
    pub fn new(payload: &'a [u8]) -> Result<Self, CdrError> {
        if payload.len() < HEADER_LE.len() {
            return Err(CdrError::NoHeader { len: payload.len() });
        }
        if payload[..2] != HEADER_LE[..2] {
            return Err(CdrError::Encapsulation {
                got: [payload[0], payload[1]],
            });
        }
        // Bytes 2 and 3 are the options; plain CDR gives them no meaning a reader must act on.
        Ok(Reader {
            buf: payload,
            pos: HEADER_LE.len(),
        })
    }

    /// The byte offset the reader stands on.
    pub fn offset(&self) -> usize {
        self.pos
    }

    /// Fails unless at most [`MAX_TRAILING`] bytes are left.
    pub fn finish(&self) -> Result<(), CdrError> {
        let extra = self.buf.len() - self.pos;
        if extra > MAX_TRAILING {
            return Err(CdrError::Trailing { extra });
        }
        Ok(())
    }

    fn take(&mut self, n: usize, what: &'static str) -> Result<&'a [u8], CdrError> {
        let left = self.buf.len() - self.pos;
        if n > left {
            return Err(CdrError::Truncated {
                offset: self.pos,
                what,
                need: n,
                left,
            });
        }
        let s = &self.buf[self.pos..self.pos + n];
        self.pos += n;
        Ok(s)
    }

    fn align(&mut self, n: usize, what: &'static str) -> Result<(), CdrError> {
        let pos = self.pos - HEADER_LE.len();
        let pad = (n - pos % n) % n;
        self.take(pad, what).map(|_| ())
    }

    fn fixed<const N: usize>(&mut self, what: &'static str) -> Result<[u8; N], CdrError> {
        self.align(N, what)?;
        let s = self.take(N, what)?;
        let mut a = [0u8; N];
        a.copy_from_slice(s);
        Ok(a)
    }

    pub fn u8(&mut self, what: &'static str) -> Result<u8, CdrError> {
        Ok(self.take(1, what)?[0])
    }
    pub fn i8(&mut self, what: &'static str) -> Result<i8, CdrError> {
        Ok(self.take(1, what)?[0] as i8)
    }
    pub fn bool(&mut self, what: &'static str) -> Result<bool, CdrError> {
        let offset = self.pos;
        match self.u8(what)? {
            0 => Ok(false),
            1 => Ok(true),
            value => Err(CdrError::BadBool {
                offset,
                what,
                value,
            }),
        }
    }
    pub fn u16(&mut self, what: &'static str) -> Result<u16, CdrError> {
        Ok(u16::from_le_bytes(self.fixed(what)?))
    }
    pub fn i32(&mut self, what: &'static str) -> Result<i32, CdrError> {
        Ok(i32::from_le_bytes(self.fixed(what)?))
    }
    pub fn u32(&mut self, what: &'static str) -> Result<u32, CdrError> {
        Ok(u32::from_le_bytes(self.fixed(what)?))
    }
    pub fn f32(&mut self, what: &'static str) -> Result<f32, CdrError> {
        Ok(f32::from_le_bytes(self.fixed(what)?))
    }
    pub fn f64(&mut self, what: &'static str) -> Result<f64, CdrError> {
        Ok(f64::from_le_bytes(self.fixed(what)?))
    }
    pub fn f64_array<const N: usize>(&mut self, what: &'static str) -> Result<[f64; N], CdrError> {
        let mut a = [0.0; N];
        for v in &mut a {
            *v = self.f64(what)?;
        }
        Ok(a)
    }

    /// A sequence's element count, refused above `max` or above what the rest of the payload
    /// could hold at `min_element_bytes` each (so a hostile count allocates nothing).
    pub fn count(
        &mut self,
        what: &'static str,
        max: usize,
        min_element_bytes: usize,
    ) -> Result<usize, CdrError> {
        let offset = self.pos;
        let n = self.u32(what)? as usize;
        if n > max {
            return Err(CdrError::TooLong {
                offset,
                what,
                len: n,
                max,
            });
        }
        let left = self.buf.len() - self.pos;
        if n.saturating_mul(min_element_bytes.max(1)) > left {
            return Err(CdrError::Truncated {
                offset: self.pos,
                what,
                need: n * min_element_bytes.max(1),
                left,
            });
        }
        Ok(n)
    }

    /// A string of at most `max` bytes (without its NUL), valid UTF-8, NUL-terminated, with no
    /// NUL inside.
    pub fn string(&mut self, what: &'static str, max: usize) -> Result<String, CdrError> {
        let offset = self.pos;
        let len = self.u32(what)? as usize;
        if len == 0 {
            return Err(CdrError::BadString {
                offset,
                what,
                why: "length 0, without its terminating NUL",
            });
        }
        if len - 1 > max {
            return Err(CdrError::TooLong {
                offset,
                what,
                len: len - 1,
                max,
            });
        }
        let bytes = self.take(len, what)?;
        let (text, nul) = bytes.split_at(len - 1);
        if nul != [0] {
            return Err(CdrError::BadString {
                offset,
                what,
                why: "not NUL-terminated",
            });
        }
        if text.contains(&0) {
            return Err(CdrError::BadString {
                offset,
                what,
                why: "a NUL inside",
            });
        }
        match std::str::from_utf8(text) {
            Ok(s) => Ok(s.to_string()),
            Err(_) => Err(CdrError::BadString {
                offset,
                what,
                why: "not UTF-8",
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn primitives_are_aligned_from_the_first_byte_after_the_header() {
        let mut out = Vec::new();
        let mut w = Writer::new(&mut out);
        w.u8(7);
        w.f64(1.0);
        w.u16(0x0102);
        w.string("ab");
        // header | 07 | 7 bytes pad | 1.0 LE | 01 02 LE | pad 2 | len 3 | 'a' 'b' 0
        let mut expected = vec![0, 1, 0, 0, 7, 0, 0, 0, 0, 0, 0, 0];
        expected.extend_from_slice(&1.0f64.to_le_bytes());
        expected.extend_from_slice(&[0x02, 0x01, 0, 0, 3, 0, 0, 0, b'a', b'b', 0]);
        assert_eq!(out, expected);

        let mut r = Reader::new(&out).unwrap();
        assert_eq!(r.u8("a").unwrap(), 7);
        assert_eq!(r.f64("b").unwrap(), 1.0);
        assert_eq!(r.u16("c").unwrap(), 0x0102);
        assert_eq!(r.string("d", 8).unwrap(), "ab");
        r.finish().unwrap();
    }

    #[test]
    fn a_big_endian_payload_is_refused_by_name() {
        let e = Reader::new(&[0, 0, 0, 0]).err().unwrap();
        assert_eq!(e, CdrError::Encapsulation { got: [0, 0] });
        assert!(e.to_string().contains("little-endian"));
    }

    #[test]
    fn a_hostile_sequence_count_is_refused_before_any_allocation() {
        let mut out = Vec::new();
        let mut w = Writer::new(&mut out);
        w.u32(u32::MAX);
        let mut r = Reader::new(&out).unwrap();
        assert!(matches!(
            r.count("names", 64, 4),
            Err(CdrError::TooLong { len, max: 64, .. }) if len == u32::MAX as usize
        ));
        let mut r = Reader::new(&out).unwrap();
        assert!(matches!(
            r.count("names", usize::MAX, 8),
            Err(CdrError::Truncated { .. })
        ));
    }

    #[test]
    fn strings_must_be_terminated_utf8_without_inner_nul() {
        for (bytes, why) in [
            (&[2u8, 0, 0, 0, b'a', b'b'][..], "not NUL-terminated"),
            (&[3, 0, 0, 0, b'a', 0, 0][..], "a NUL inside"),
            (&[2, 0, 0, 0, 0xff, 0][..], "not UTF-8"),
            (&[0, 0, 0, 0][..], "length 0, without its terminating NUL"),
        ] {
            let mut payload = HEADER_LE.to_vec();
            payload.extend_from_slice(bytes);
            let mut r = Reader::new(&payload).unwrap();
            match r.string("frame_id", 16) {
                Err(CdrError::BadString { why: w, .. }) => assert_eq!(w, why),
                other => panic!("{bytes:?}: {other:?}"),
            }
        }
    }

    #[test]
    fn a_bool_other_than_0_or_1_is_an_error() {
        let payload = [0, 1, 0, 0, 2];
        let mut r = Reader::new(&payload).unwrap();
        assert!(matches!(
            r.bool("data"),
            Err(CdrError::BadBool { value: 2, .. })
        ));
    }
}
