//! ROS 2's CDR encoding (XCDR1, little-endian: what `rmw` writes and Foxglove and
//! PlotJuggler read for `ros2msg` schemas): a 4-byte encapsulation header, then each field
//! little-endian at an offset that is a multiple of its size (counted from after the
//! header); a string is its byte length + 1 as `uint32`, the bytes and a NUL; `uint8[]` is its
//! length as `uint32` and the bytes.

use super::channels::Fields;

/// The encapsulation header: CDR, little-endian, no options.
const HEADER: [u8; 4] = [0x00, 0x01, 0x00, 0x00];

/// One message being encoded.
#[derive(Debug, Default)]
pub struct Cdr {
    /// The encoded bytes (header included).
    pub buf: Vec<u8>,
}

impl Cdr {
    /// Starts a new message in the buffer.
    pub fn start(&mut self) {
        self.buf.clear();
        self.buf.extend_from_slice(&HEADER);
    }

    fn align(&mut self, size: usize) {
        let offset = self.buf.len() - HEADER.len();
        let pad = (size - offset % size) % size;
        self.buf.resize(self.buf.len() + pad, 0);
    }

    fn u32_len(&mut self, n: usize) {
        self.align(4);
        // Frame payloads and names: far below 2^32 bytes.
        let n = u32::try_from(n).unwrap_or(u32::MAX);
        self.buf.extend_from_slice(&n.to_le_bytes());
    }
}

impl Fields for Cdr {
    fn f64(&mut self, _: &'static str, v: f64) {
        self.align(8);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }
    fn f32(&mut self, _: &'static str, v: f32) {
        self.align(4);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }
    fn u32(&mut self, _: &'static str, v: u32) {
        self.align(4);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }
    fn u16(&mut self, _: &'static str, v: u16) {
        self.align(2);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }
    fn u8(&mut self, _: &'static str, v: u8) {
        self.buf.push(v);
    }
    fn bool(&mut self, _: &'static str, v: bool) {
        self.buf.push(u8::from(v));
    }
    fn str(&mut self, _: &'static str, v: &str) {
        self.u32_len(v.len() + 1);
        self.buf.extend_from_slice(v.as_bytes());
        self.buf.push(0);
    }
    fn bytes(&mut self, _: &'static str, v: &[u8]) {
        self.u32_len(v.len());
        self.buf.extend_from_slice(v);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_are_aligned_to_their_size_after_the_header() {
        let mut c = Cdr::default();
        c.start();
        c.u8("a", 1);
        c.f64("b", 1.5);
        c.u16("c", 0x0203);
        c.str("d", "ab");
        c.u8("e", 9);
        c.bytes("f", &[7, 8]);
        let mut want = vec![0, 1, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0];
        want.extend_from_slice(&1.5f64.to_le_bytes());
        want.extend_from_slice(&[3, 2, 0, 0, 3, 0, 0, 0, b'a', b'b', 0, 9]);
        want.extend_from_slice(&[2, 0, 0, 0, 7, 8]);
        assert_eq!(c.buf, want);
    }
}
