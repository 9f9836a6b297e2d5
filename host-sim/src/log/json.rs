//! JSON messages and their JSON Schema (MCAP's `json` message encoding with a `jsonschema`
//! schema): one object per message, fields in schema order, floats in their shortest
//! round-trip form (a non-finite float, which JSON has no number for, is `null`).

use super::channels::{Fields, Kind, Schema};

/// One message being encoded.
#[derive(Default)]
pub struct Json {
    /// The encoded object.
    pub buf: Vec<u8>,
    ryu: ryu::Buffer,
    itoa: [u8; 20],
}

impl std::fmt::Debug for Json {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Json").field("buf", &self.buf).finish()
    }
}

impl Json {
    /// Starts a new message in the buffer.
    pub fn start(&mut self) {
        self.buf.clear();
        self.buf.push(b'{');
    }

    /// Closes the object.
    pub fn end(&mut self) {
        match self.buf.last_mut() {
            Some(last) if *last == b',' => *last = b'}',
            _ => self.buf.push(b'}'),
        }
    }

    fn key(&mut self, name: &str) {
        self.buf.push(b'"');
        self.buf.extend_from_slice(name.as_bytes());
        self.buf.extend_from_slice(b"\":");
    }

    fn uint(&mut self, v: u64) {
        let mut n = v;
        let mut i = self.itoa.len();
        loop {
            i -= 1;
            // n % 10 < 10.
            #[allow(clippy::cast_possible_truncation)]
            let d = (n % 10) as u8;
            if let Some(slot) = self.itoa.get_mut(i) {
                *slot = b'0' + d;
            }
            n /= 10;
            if n == 0 || i == 0 {
                break;
            }
        }
        self.buf
            .extend_from_slice(self.itoa.get(i..).unwrap_or(&[]));
    }

    fn float(&mut self, finite: bool, text: impl FnOnce(&mut ryu::Buffer) -> &str) {
        if finite {
            let s = text(&mut self.ryu);
            self.buf.extend_from_slice(s.as_bytes());
        } else {
            self.buf.extend_from_slice(b"null");
        }
        self.buf.push(b',');
    }
}

impl Fields for Json {
    fn f64(&mut self, name: &'static str, v: f64) {
        self.key(name);
        self.float(v.is_finite(), |b| b.format_finite(v));
    }
    fn f32(&mut self, name: &'static str, v: f32) {
        self.key(name);
        self.float(v.is_finite(), |b| b.format_finite(v));
    }
    fn u32(&mut self, name: &'static str, v: u32) {
        self.key(name);
        self.uint(u64::from(v));
        self.buf.push(b',');
    }
    fn u16(&mut self, name: &'static str, v: u16) {
        self.u32(name, u32::from(v));
    }
    fn u8(&mut self, name: &'static str, v: u8) {
        self.u32(name, u32::from(v));
    }
    fn bool(&mut self, name: &'static str, v: bool) {
        self.key(name);
        self.buf
            .extend_from_slice(if v { b"true," } else { b"false," });
    }
    fn str(&mut self, name: &'static str, v: &str) {
        self.key(name);
        // Mode names: plain ASCII, nothing to escape.
        self.buf.push(b'"');
        self.buf.extend_from_slice(v.as_bytes());
        self.buf.extend_from_slice(b"\",");
    }
    fn bytes(&mut self, name: &'static str, v: &[u8]) {
        self.key(name);
        self.buf.push(b'[');
        for &b in v {
            self.uint(u64::from(b));
            self.buf.push(b',');
        }
        if let Some(last) = self.buf.last_mut().filter(|l| **l == b',') {
            *last = b']';
        } else {
            self.buf.push(b']');
        }
        self.buf.push(b',');
    }
}

/// The JSON Schema of a field list (every field required).
pub fn json_schema(schema: &Schema, title: &str) -> String {
    let properties: serde_json::Map<String, serde_json::Value> = schema
        .0
        .iter()
        .map(|&(name, kind)| {
            let t = match kind {
                Kind::F64 | Kind::F32 => serde_json::json!({"type": "number"}),
                Kind::U32 | Kind::U16 | Kind::U8 => {
                    serde_json::json!({"type": "integer", "minimum": 0})
                }
                Kind::Bool => serde_json::json!({"type": "boolean"}),
                Kind::Str => serde_json::json!({"type": "string"}),
                Kind::Bytes => serde_json::json!({
                    "type": "array",
                    "items": {"type": "integer", "minimum": 0, "maximum": 255}
                }),
            };
            (name.to_owned(), t)
        })
        .collect();
    let required: Vec<&str> = schema.0.iter().map(|(name, _)| *name).collect();
    serde_json::json!({
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": title,
        "type": "object",
        "properties": properties,
        "required": required,
    })
    .to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_message_is_valid_json_with_every_field() {
        let mut j = Json::default();
        j.start();
        j.u32("tick", 1200);
        j.f64("x", 0.1 + 0.2);
        j.f32("y", f32::NAN);
        j.bool("ok", true);
        j.str("name", "autopilot");
        j.bytes("data", &[0, 255]);
        j.bytes("none", &[]);
        j.end();
        let v: serde_json::Value = serde_json::from_slice(&j.buf).unwrap();
        assert_eq!(v["tick"], 1200);
        assert_eq!(v["x"].as_f64().unwrap().to_bits(), (0.1f64 + 0.2).to_bits());
        assert!(v["y"].is_null());
        assert_eq!(v["ok"], true);
        assert_eq!(v["name"], "autopilot");
        assert_eq!(v["data"], serde_json::json!([0, 255]));
        assert_eq!(v["none"], serde_json::json!([]));
    }
}
