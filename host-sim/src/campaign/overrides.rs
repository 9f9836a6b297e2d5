//! `key=value` overrides of a scenario and its vehicle file, by dotted TOML path.
//!
//! A key is a dotted path into the scenario file (`environment.waves.seed`,
//! `sensors.model`, `initial.depth`), or, after `vehicle.`, into the vehicle file the scenario
//! names (`vehicle.mass.mass`, `vehicle.mass.cg[2]`, `vehicle.fins[*].lift.slope`). A segment
//! may index an array (`[2]`) or name every element (`[*]`). Missing tables on the way are
//! created (`environment.current.speed` adds a current to a scenario without one); a key the
//! file's schema does not know is refused when the file is checked, and the error names the
//! key. Values are TOML (`0.2`, `7`, `true`, `"ideal"`); text that is not a TOML value is
//! taken as a string (`--set sensors.model=ideal`).

use toml::{Table, Value};

/// Why an override could not be applied.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("`{key}`: {problem}")]
pub struct OverrideError {
    /// The key as written.
    pub key: String,
    /// What is wrong.
    pub problem: String,
}

/// One segment of a path: a table key, optionally indexing an array.
#[derive(Clone, Debug, PartialEq, Eq)]
enum Segment {
    Key(String),
    Index(String, usize),
    Every(String),
}

/// A parsed key: which document, and the path in it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Key {
    /// The key as written.
    pub text: String,
    /// True for `vehicle.…` (the vehicle file).
    pub vehicle: bool,
    path: Vec<Segment>,
}

impl Key {
    /// Parses a dotted key.
    ///
    /// # Errors
    /// An empty segment, a bad index, or `vehicle.` with nothing after it.
    pub fn parse(text: &str) -> Result<Self, OverrideError> {
        let bad = |problem: &str| OverrideError {
            key: text.to_owned(),
            problem: problem.to_owned(),
        };
        let mut parts: Vec<&str> = text.split('.').collect();
        let vehicle = parts.len() > 1 && parts.first() == Some(&"vehicle");
        if vehicle {
            parts.remove(0);
        }
        let mut path = Vec::with_capacity(parts.len());
        for part in parts {
            let (name, index) = match part.split_once('[') {
                None => (part, None),
                Some((name, rest)) => {
                    let inner = rest
                        .strip_suffix(']')
                        .ok_or_else(|| bad("an index must be written `[n]` or `[*]`"))?;
                    (name, Some(inner))
                }
            };
            if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
                return Err(bad(
                    "each segment must be a name of letters, digits and `_`",
                ));
            }
            path.push(match index {
                None => Segment::Key(name.to_owned()),
                Some("*") => Segment::Every(name.to_owned()),
                Some(n) => Segment::Index(
                    name.to_owned(),
                    n.parse()
                        .map_err(|_| bad("an index must be a number or `*`"))?,
                ),
            });
        }
        Ok(Self {
            text: text.to_owned(),
            vehicle,
            path,
        })
    }

    fn error(&self, problem: impl Into<String>) -> OverrideError {
        OverrideError {
            key: self.text.clone(),
            problem: problem.into(),
        }
    }

    /// Sets the key in `doc` to `f(old value)` at every place it names (several with `[*]`).
    ///
    /// # Errors
    /// A path through something that is not a table or array, an index past the end, or
    /// what `f` refuses.
    pub fn update(
        &self,
        doc: &mut Table,
        f: &mut dyn FnMut(Option<&Value>) -> Result<Value, String>,
    ) -> Result<(), OverrideError> {
        update_in(doc, &self.path, f).map_err(|problem| self.error(problem))
    }

    /// Sets the key in `doc` to `value`.
    ///
    /// # Errors
    /// As [`Key::update`].
    pub fn set(&self, doc: &mut Table, value: &Value) -> Result<(), OverrideError> {
        self.update(doc, &mut |_| Ok(value.clone()))
    }
}

fn update_in(
    table: &mut Table,
    path: &[Segment],
    f: &mut dyn FnMut(Option<&Value>) -> Result<Value, String>,
) -> Result<(), String> {
    let Some((first, rest)) = path.split_first() else {
        return Err("empty key".to_owned());
    };
    match first {
        Segment::Key(name) => {
            if rest.is_empty() {
                let new = f(table.get(name))?;
                table.insert(name.clone(), new);
                return Ok(());
            }
            let next = table
                .entry(name.clone())
                .or_insert_with(|| Value::Table(Table::new()));
            match next {
                Value::Table(t) => update_in(t, rest, f),
                _ => Err(format!("`{name}` is not a table")),
            }
        }
        Segment::Index(name, i) => {
            let items = array(table, name)?;
            let len = items.len();
            let item = items
                .get_mut(*i)
                .ok_or_else(|| format!("`{name}` has {len} elements: no [{i}]"))?;
            update_item(item, rest, f)
        }
        Segment::Every(name) => {
            let items = array(table, name)?;
            if items.is_empty() {
                return Err(format!("`{name}` is empty: [*] names nothing"));
            }
            for item in items.iter_mut() {
                update_item(item, rest, f)?;
            }
            Ok(())
        }
    }
}

fn array<'a>(table: &'a mut Table, name: &str) -> Result<&'a mut Vec<Value>, String> {
    match table.get_mut(name) {
        Some(Value::Array(a)) => Ok(a),
        Some(_) => Err(format!("`{name}` is not an array")),
        None => Err(format!(
            "`{name}` is not in the file (an index needs an array)"
        )),
    }
}

fn update_item(
    item: &mut Value,
    rest: &[Segment],
    f: &mut dyn FnMut(Option<&Value>) -> Result<Value, String>,
) -> Result<(), String> {
    if rest.is_empty() {
        *item = f(Some(item))?;
        return Ok(());
    }
    match item {
        Value::Table(t) => update_in(t, rest, f),
        _ => Err("an array element on the way is not a table".to_owned()),
    }
}

/// One `key=value`.
#[derive(Clone, Debug, PartialEq)]
pub struct Override {
    /// Where.
    pub key: Key,
    /// What.
    pub value: Value,
}

impl Override {
    /// Parses `key=value` (the value as TOML, or else as a string).
    ///
    /// # Errors
    /// No `=`, or a bad key.
    pub fn parse(text: &str) -> Result<Self, OverrideError> {
        let (key, value) = text.split_once('=').ok_or_else(|| OverrideError {
            key: text.to_owned(),
            problem: "expected key=value".to_owned(),
        })?;
        Ok(Self {
            key: Key::parse(key.trim())?,
            value: parse_value(value.trim()),
        })
    }
}

/// `text` as a TOML value, or as a string when it is not one.
pub fn parse_value(text: &str) -> Value {
    format!("v = {text}")
        .parse::<Table>()
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| Value::String(text.to_owned()))
}

/// Applies each override to the scenario or the vehicle document it names.
///
/// # Errors
/// The first that cannot be applied.
pub fn apply(
    overrides: &[Override],
    scenario: &mut Table,
    vehicle: &mut Table,
) -> Result<(), OverrideError> {
    for o in overrides {
        let doc = if o.key.vehicle {
            &mut *vehicle
        } else {
            &mut *scenario
        };
        o.key.set(doc, &o.value)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn doc(text: &str) -> Table {
        text.parse().unwrap()
    }

    #[test]
    fn a_dotted_key_sets_a_nested_value_and_creates_missing_tables() {
        let mut d = doc("[environment]\nsuction = true\n");
        Override::parse("environment.current.speed=0.25")
            .unwrap()
            .key
            .set(&mut d, &Value::Float(0.25))
            .unwrap();
        assert_eq!(d["environment"]["current"]["speed"].as_float(), Some(0.25));
        assert_eq!(d["environment"]["suction"].as_bool(), Some(true));
    }

    #[test]
    fn an_index_and_a_star_reach_array_elements() {
        let mut d = doc("cg = [0.0, 0.0, 0.02]\n[[fins]]\nslope = 3.0\n[[fins]]\nslope = 4.0\n");
        Key::parse("cg[2]")
            .unwrap()
            .set(&mut d, &Value::Float(0.03))
            .unwrap();
        assert_eq!(d["cg"][2].as_float(), Some(0.03));
        Key::parse("fins[*].slope")
            .unwrap()
            .update(&mut d, &mut |old| {
                Ok(Value::Float(old.and_then(Value::as_float).unwrap() * 2.0))
            })
            .unwrap();
        assert_eq!(d["fins"][0]["slope"].as_float(), Some(6.0));
        assert_eq!(d["fins"][1]["slope"].as_float(), Some(8.0));
        let err = Key::parse("cg[3]")
            .unwrap()
            .set(&mut d, &Value::Float(0.0))
            .unwrap_err();
        assert_eq!(err.to_string(), "`cg[3]`: `cg` has 3 elements: no [3]");
    }

    #[test]
    fn vehicle_keys_go_to_the_vehicle_document_and_values_parse_as_toml_or_text() {
        let o = Override::parse("vehicle.mass.mass=31").unwrap();
        assert!(o.key.vehicle);
        assert_eq!(o.value, Value::Integer(31));
        let s = Override::parse("sensors.model=ideal").unwrap();
        assert!(!s.key.vehicle);
        assert_eq!(s.value, Value::String("ideal".to_owned()));
        // `vehicle` alone is the scenario's vehicle file.
        assert!(!Key::parse("vehicle").unwrap().vehicle);
    }

    #[test]
    fn malformed_keys_are_refused_with_the_key_named() {
        for bad in ["a..b", "fins[x].slope", "fins[1", "", "a.b c", "noequals"] {
            let e = Override::parse(&format!("{bad}=1")).err();
            let e2 = Override::parse(bad).err();
            assert!(e.is_some() || bad == "noequals", "{bad}");
            if bad == "noequals" {
                assert!(e2.unwrap().to_string().contains("key=value"));
            }
        }
        let mut d = doc("name = \"x\"\n");
        let e = Key::parse("name.first")
            .unwrap()
            .set(&mut d, &Value::Integer(1))
            .unwrap_err();
        assert_eq!(e.to_string(), "`name.first`: `name` is not a table");
    }
}
