//! The results table: one CSV row per run, sorted by run index.
//!
//! Columns: `run`, the varied inputs in key order (a scaled key's column is
//! `scale:<key>`, the factor), `status` (`ok` or `failed`), `faults` (the latched fault bits
//! at the end, hex), `mode` (at the end), `warnings` (how many the run's summary has), one
//! column per figure (every figure any run reported, in the order they first appear, runs
//! in index order; empty where a run has none), `error` (why a run failed). Numbers are in
//! their shortest round-trip form (`ryu`), so a cell read back is the run's value bit for
//! bit. No cell holds a comma, a quote or a line break (they are replaced in the error
//! text), so the table needs no quoting. The table is a function of the rows alone: the
//! table of merged shards is byte for byte the one-process table.

use std::fmt::Write as _;
use toml::Value;

/// One run's row.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Row {
    /// Run index.
    pub run: u64,
    /// The varied inputs, formatted, in key order.
    pub inputs: Vec<String>,
    /// `ok` or `failed`.
    pub status: String,
    /// Fault bits latched at the end (`0x0000`; empty for a failed run).
    pub faults: String,
    /// Mode at the end.
    pub mode: String,
    /// Warnings in the run's summary.
    pub warnings: usize,
    /// (figure key, formatted value or empty).
    pub figures: Vec<(String, String)>,
    /// Why it failed (empty when it did not).
    pub error: String,
}

impl Row {
    /// True when the run failed.
    pub fn failed(&self) -> bool {
        self.status != "ok"
    }

    /// True when faults were latched at the end.
    pub fn faulted(&self) -> bool {
        !self.faults.is_empty() && self.faults != "0x0000"
    }

    /// The value of figure `key`.
    pub fn figure(&self, key: &str) -> Option<f64> {
        self.figures
            .iter()
            .find(|(k, _)| k == key)
            .and_then(|(_, v)| v.parse().ok())
    }
}

/// A cell without commas, quotes or line breaks.
pub fn clean(text: &str) -> String {
    text.chars()
        .map(|c| match c {
            ',' => ';',
            '"' => '\'',
            '\n' | '\r' => ' ',
            c => c,
        })
        .collect()
}

/// An input value as a cell.
pub fn cell(v: &Value) -> String {
    match v {
        Value::Float(x) => ryu::Buffer::new().format(*x).to_owned(),
        Value::Integer(i) => i.to_string(),
        Value::String(s) => clean(s),
        Value::Boolean(b) => b.to_string(),
        other => clean(&other.to_string()),
    }
}

/// A figure as a cell.
pub fn number(v: Option<f64>) -> String {
    v.map_or_else(String::new, |x| ryu::Buffer::new().format(x).to_owned())
}

/// The input columns, figure columns and rows of a table.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Table {
    /// Input column names.
    pub inputs: Vec<String>,
    /// Rows, sorted by run.
    pub rows: Vec<Row>,
}

const FIXED: [&str; 4] = ["status", "faults", "mode", "warnings"];

impl Table {
    /// A table of `rows` (sorted here).
    pub fn new(inputs: Vec<String>, mut rows: Vec<Row>) -> Self {
        rows.sort_by_key(|r| r.run);
        Self { inputs, rows }
    }

    /// Every figure key, in the order of first appearance.
    pub fn figure_keys(&self) -> Vec<String> {
        let mut keys: Vec<String> = Vec::new();
        for r in &self.rows {
            for (k, _) in &r.figures {
                if !keys.contains(k) {
                    keys.push(k.clone());
                }
            }
        }
        keys
    }

    /// The CSV text.
    pub fn to_csv(&self) -> String {
        let figures = self.figure_keys();
        let mut s = String::with_capacity(128 * (self.rows.len() + 1));
        s.push_str("run");
        for name in self.inputs.iter().map(String::as_str).chain(FIXED) {
            s.push(',');
            s.push_str(name);
        }
        for f in &figures {
            s.push(',');
            s.push_str(f);
        }
        s.push_str(",error\n");
        for r in &self.rows {
            let _ = write!(s, "{}", r.run);
            for v in &r.inputs {
                s.push(',');
                s.push_str(v);
            }
            let _ = write!(s, ",{},{},{},{}", r.status, r.faults, r.mode, r.warnings);
            for f in &figures {
                s.push(',');
                if let Some((_, v)) = r.figures.iter().find(|(k, _)| k == f) {
                    s.push_str(v);
                }
            }
            s.push(',');
            s.push_str(&r.error);
            s.push('\n');
        }
        s
    }

    /// Reads a table written by [`Table::to_csv`].
    ///
    /// # Errors
    /// A header or row that is not of that form (the line is named).
    pub fn from_csv(text: &str) -> Result<Self, String> {
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().ok_or("empty table")?.split(',').collect();
        let status = header
            .iter()
            .position(|h| *h == "status")
            .ok_or("no `status` column")?;
        let fixed_ok = header.first() == Some(&"run")
            && header.get(status..status + FIXED.len()) == Some(&FIXED[..])
            && header.last() == Some(&"error");
        if !fixed_ok {
            return Err("the header is not a campaign table's".to_owned());
        }
        let inputs: Vec<String> = header
            .get(1..status)
            .unwrap_or_default()
            .iter()
            .map(|s| (*s).to_owned())
            .collect();
        let first_figure = status + FIXED.len();
        let figures = header
            .get(first_figure..header.len() - 1)
            .unwrap_or_default();
        let mut rows = Vec::new();
        for (n, line) in lines.enumerate() {
            let cells: Vec<&str> = line.split(',').collect();
            let bad = || format!("line {}: not a row of this table", n + 2);
            if cells.len() != header.len() {
                return Err(bad());
            }
            let get = |i: usize| cells.get(i).copied().unwrap_or_default().to_owned();
            rows.push(Row {
                run: get(0).parse().map_err(|_| bad())?,
                inputs: (1..status).map(get).collect(),
                status: get(status),
                faults: get(status + 1),
                mode: get(status + 2),
                warnings: get(status + 3).parse().map_err(|_| bad())?,
                figures: figures
                    .iter()
                    .enumerate()
                    .filter(|(i, _)| !get(first_figure + i).is_empty())
                    .map(|(i, k)| ((*k).to_owned(), get(first_figure + i)))
                    .collect(),
                error: get(header.len() - 1),
            });
        }
        Ok(Self::new(inputs, rows))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(run: u64, figures: &[(&str, &str)]) -> Row {
        Row {
            run,
            inputs: vec![format!("0.{run}")],
            status: "ok".to_owned(),
            faults: "0x0000".to_owned(),
            mode: "autopilot".to_owned(),
            warnings: 0,
            figures: figures
                .iter()
                .map(|(k, v)| ((*k).to_owned(), (*v).to_owned()))
                .collect(),
            error: String::new(),
        }
    }

    #[test]
    fn a_table_is_sorted_by_run_and_reads_back_equal() {
        let mut failed = row(1, &[]);
        failed.status = "failed".to_owned();
        failed.faults = String::new();
        failed.error = clean("plant diverged, at \"tick\" 3\n");
        let t = Table::new(
            vec!["environment.waves.seed".to_owned()],
            vec![
                row(2, &[("a", "1.5"), ("b", "2e-5")]),
                failed,
                row(0, &[("a", "0.25")]),
            ],
        );
        let csv = t.to_csv();
        let expected = "run,environment.waves.seed,status,faults,mode,warnings,a,b,error\n\
                        0,0.0,ok,0x0000,autopilot,0,0.25,,\n\
                        1,0.1,failed,,autopilot,0,,,plant diverged; at 'tick' 3 \n\
                        2,0.2,ok,0x0000,autopilot,0,1.5,2e-5,\n";
        assert_eq!(csv, expected);
        let back = Table::from_csv(&csv).unwrap();
        assert_eq!(back, t);
        assert_eq!(back.to_csv(), csv);
        assert_eq!(back.rows[2].figure("b"), Some(2e-5));
    }

    #[test]
    fn a_text_that_is_not_a_campaign_table_is_refused() {
        assert!(Table::from_csv("").is_err());
        assert!(Table::from_csv("tick,time_s\n0,0\n").is_err());
        let e = Table::from_csv("run,status,faults,mode,warnings,error\n0,ok\n").unwrap_err();
        assert_eq!(e, "line 2: not a row of this table");
    }
}
