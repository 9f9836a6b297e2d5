//! A 600 s closed-loop REMUS 100 run at a 100 Hz control rate with logging on: the plant
//! (RK4, one step per tick), the sensors, the control core in-process, one record per tick
//! and the log (CSV, or MCAP with CDR or JSON messages) formatted into memory. Reports
//! simulated time / wall time and, from one profiled run first, where the time goes: each
//! phase of the loop, and each log format's encoding timed on its own.
//!
//! `cargo bench -p host-sim --bench closed_loop`

use criterion::{Criterion, Throughput};
use host_sim::link::{self, Kind};
use host_sim::log::mcap::{Encoding, McapStream, write_mcap};
use host_sim::runner::{self, RunOptions};
use host_sim::scenario::Scenario;
use std::hint::black_box;
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// 600 s at 100 Hz.
const TICKS: u32 = 60_000;

fn scenario() -> Scenario {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenarios/remus_heading_step.toml");
    let mut s = Scenario::from_file(&path).unwrap_or_else(|e| panic!("{e}"));
    s.ticks = TICKS;
    s
}

/// One full run with logging: records + CSV text (into `csv`, after the run).
fn run(s: &Scenario, options: RunOptions, csv: &mut Vec<u8>) -> runner::RunOutput {
    let mut computer =
        link::open(&Kind::InProcess, s.preset, s.period).unwrap_or_else(|e| panic!("{e}"));
    let out =
        runner::run(s, computer.as_mut(), options, &mut |_| {}).unwrap_or_else(|e| panic!("{e}"));
    csv.clear();
    host_sim::log::write_csv(&out.records, csv).unwrap_or_else(|e| panic!("{e}"));
    out
}

fn profile(s: &Scenario) {
    let mut csv = Vec::new();
    // Warm up (page in, caches), then measure.
    let _ = run(s, RunOptions::default(), &mut csv);
    let t0 = Instant::now();
    let out = run(
        s,
        RunOptions {
            profile: true,
            ..RunOptions::default()
        },
        &mut csv,
    );
    let total = t0.elapsed();
    let t1 = Instant::now();
    host_sim::log::write_csv(&out.records, &mut csv).unwrap_or_else(|e| panic!("{e}"));
    let csv_time = t1.elapsed();
    let mcap = |encoding| {
        let mut file = std::io::Cursor::new(Vec::with_capacity(64 << 20));
        let t = Instant::now();
        write_mcap(&out.records, &mut file, encoding).unwrap_or_else(|e| panic!("{e}"));
        (t.elapsed(), file.into_inner().len())
    };
    let (cdr_time, cdr_size) = mcap(Encoding::Cdr);
    let (json_time, json_size) = mcap(Encoding::Json);
    let p = out.profile.unwrap_or_default();
    let simulated = s.duration();
    let per_tick = |d: Duration| d.as_secs_f64() * 1e9 / f64::from(TICKS);
    println!("closed loop, {simulated:.0} s simulated, {TICKS} ticks, profiled run (timers on):");
    println!(
        "  total      {:>8.1} ms  {:>7.0}x real time",
        total.as_secs_f64() * 1e3,
        simulated / total.as_secs_f64()
    );
    for (name, d) in [
        ("plant", p.plant),
        ("sensors", p.sensors),
        ("firmware", p.flight_computer),
        ("record", p.record),
        ("csv", csv_time),
        ("mcap cdr", cdr_time),
        ("mcap json", json_time),
    ] {
        println!(
            "  {name:<10} {:>8.1} ms  {:>6.0} ns/tick  {:>5.1} %",
            d.as_secs_f64() * 1e3,
            per_tick(d),
            100.0 * d.as_secs_f64() / total.as_secs_f64()
        );
    }
    println!("  (the log rows are each format's encoding alone, after the run, one thread)");
    for (name, size) in [
        ("csv", csv.len()),
        ("mcap cdr", cdr_size),
        ("mcap json", json_size),
    ] {
        println!("  {name:<10} {:>8.1} MB", size as f64 / 1e6);
    }
}

/// Hands every record to the MCAP stream.
struct Streaming<'a>(&'a mut McapStream);

impl runner::Observer for Streaming<'_> {
    fn record(&mut self, record: &runner::Record) {
        self.0.record(record);
    }
}

fn main() {
    let s = scenario();
    profile(&s);
    let mut c = Criterion::default().configure_from_args();
    let mut g = c.benchmark_group("closed_loop");
    g.sample_size(10).measurement_time(Duration::from_secs(15));
    // Elements = simulated seconds: criterion's "elem/s" is then the real-time factor.
    g.throughput(Throughput::Elements(600));
    let mut csv = Vec::with_capacity(40 << 20);
    g.bench_function("remus_600s_100hz_logged", |b| {
        b.iter(|| black_box(run(&s, RunOptions::default(), &mut csv).records.len()));
    });
    // What `host-sim run` does: the CSV formatted on a second thread as the run goes
    // (bytes discarded, so no disk in the figure).
    g.bench_function("remus_600s_100hz_logged_streaming", |b| {
        b.iter(|| {
            let mut computer =
                link::open(&Kind::InProcess, s.preset, s.period).unwrap_or_else(|e| panic!("{e}"));
            let mut stream = host_sim::log::CsvStream::new(std::io::sink());
            let out =
                runner::run_observed(&s, computer.as_mut(), RunOptions::default(), &mut stream)
                    .unwrap_or_else(|e| panic!("{e}"));
            stream.finish().unwrap_or_else(|e| panic!("{e}"));
            black_box(out.records.len())
        });
    });
    // The loop with no log at all: the ceiling any log can reach.
    g.bench_function("remus_600s_100hz_unlogged", |b| {
        b.iter(|| {
            let mut computer =
                link::open(&Kind::InProcess, s.preset, s.period).unwrap_or_else(|e| panic!("{e}"));
            let out = runner::run(&s, computer.as_mut(), RunOptions::default(), &mut |_| {})
                .unwrap_or_else(|e| panic!("{e}"));
            black_box(out.records.len())
        });
    });
    // `host-sim run --log mcap` (and `mcap-json`): the MCAP file written on a second thread
    // as the run goes, into memory.
    for (name, encoding) in [
        ("remus_600s_100hz_mcap_streaming", Encoding::Cdr),
        ("remus_600s_100hz_mcap_json_streaming", Encoding::Json),
    ] {
        g.bench_function(name, |b| {
            b.iter(|| {
                let mut computer = link::open(&Kind::InProcess, s.preset, s.period)
                    .unwrap_or_else(|e| panic!("{e}"));
                let mut stream =
                    McapStream::new(std::io::Cursor::new(Vec::with_capacity(64 << 20)), encoding);
                let mut observer = Streaming(&mut stream);
                let out = runner::run_observed(
                    &s,
                    computer.as_mut(),
                    RunOptions::default(),
                    &mut observer,
                )
                .unwrap_or_else(|e| panic!("{e}"));
                stream.finish().unwrap_or_else(|e| panic!("{e}"));
                black_box(out.records.len())
            });
        });
    }
    g.finish();
    c.final_summary();
}
