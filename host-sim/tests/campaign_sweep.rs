//! `host-sim sweep`: the table does not depend on threads or shards, a replayed run has its
//! row's figures, and bad campaigns, shard specs and merges are refused with what is wrong.

use clap::Parser;
use host_sim::campaign::Campaign;
use host_sim::campaign::sweep::{self, LogLevel, Options, Shard};
use host_sim::cli::{Cli, main};
use std::path::{Path, PathBuf};

fn small() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/campaigns/small.toml")
}

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("host-sim-campaign-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn options(out: &Path, jobs: usize, shard: Option<Shard>) -> Options {
    Options {
        out: out.to_path_buf(),
        log: LogLevel::None,
        jobs: Some(jobs),
        shard,
        progress: false,
        plots: false,
    }
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn the_table_is_the_same_on_one_thread_on_two_and_merged_from_shards() {
    let campaign = Campaign::from_file(&small()).unwrap_or_else(|e| panic!("{}", e.chain()));
    let one = temp("one");
    let two = temp("two");
    sweep::sweep(&campaign, &options(&one, 1, None)).unwrap();
    let outcome = sweep::sweep(&campaign, &options(&two, 2, None)).unwrap();
    let table = read(&one.join("results.csv"));
    assert_eq!(table, read(&two.join("results.csv")));
    // 7 runs, every one ok, in index order, with the figures.
    let lines: Vec<&str> = table.lines().collect();
    assert_eq!(lines.len(), 8, "{table}");
    assert!(lines[0].starts_with("run,environment.current.toward_deg,"));
    assert!(lines[0].contains(",scale:vehicle.fins[*].lift.slope,vehicle.mass.mass,status,"));
    assert!(lines[0].contains(",depth_error_rms_m,"));
    for (i, line) in lines[1..].iter().enumerate() {
        assert!(line.starts_with(&format!("{i},")), "{line}");
        assert!(line.contains(",ok,0x0000,autopilot,"), "{line}");
    }
    // The grid alternates 0°, 90°.
    assert!(lines[2].starts_with("1,90.0,") && lines[3].starts_with("2,0.0,"));
    let s = &outcome.summary;
    assert_eq!(s["ok"], 7);
    assert_eq!(s["failed"]["count"], 0);
    assert_eq!(s["figures"]["depth_error_rms_m"]["count"], 7);
    assert_eq!(s["worst"]["figure"], "depth_error_rms_m");
    assert_eq!(s["worst"]["runs"].as_array().map(Vec::len), Some(7));
    let p = &s["provenance"];
    assert_eq!(p["campaign_seed"], 42);
    assert_eq!(p["scenario_sha256"].as_str().map(str::len), Some(64));
    assert_eq!(p["vehicle_sha256"].as_str().map(str::len), Some(64));
    assert_eq!(p["resolved_scenario"]["duration"], 6.0);
    assert!(p["git_commit"].as_str().is_some_and(|c| !c.is_empty()));

    // Three shards, merged: byte for byte the one-process table.
    let shards: Vec<PathBuf> = (0..3)
        .map(|index| {
            let dir = temp(&format!("shard{index}"));
            let shard = Shard { index, count: 3 };
            sweep::sweep(&campaign, &options(&dir, 1, Some(shard))).unwrap();
            dir
        })
        .collect();
    let merged = temp("merged");
    // Given in any order.
    let order = [shards[2].clone(), shards[0].clone(), shards[1].clone()];
    let m = sweep::merge(&order, Some(&merged), false).unwrap();
    assert_eq!(read(&merged.join("results.csv")), table);
    assert_eq!(m.summary["figures"], s["figures"]);
    assert_eq!(m.summary["worst"], s["worst"]);

    // A shard missing, a shard twice, a shard of another campaign: refused.
    let e = sweep::merge(&shards[..2], Some(&merged), false).unwrap_err();
    assert!(format!("{e:#}").contains("missing: [2]"), "{e:#}");
    let twice = [shards[0].clone(), shards[0].clone(), shards[1].clone()];
    let e = sweep::merge(&twice, Some(&merged), false).unwrap_err();
    assert!(format!("{e:#}").contains("given twice"), "{e:#}");
    let other_dir = temp("other");
    std::fs::create_dir_all(&other_dir).unwrap();
    let other_file = other_dir.join("other.toml");
    std::fs::write(
        &other_file,
        read(&small()).replace("seed = 42", "seed = 43").replace(
            "../../scenarios/",
            &format!("{}/scenarios/", env!("CARGO_MANIFEST_DIR")),
        ),
    )
    .unwrap();
    let other = Campaign::from_file(&other_file).unwrap_or_else(|e| panic!("{}", e.chain()));
    let foreign = other_dir.join("shard2");
    sweep::sweep(
        &other,
        &options(&foreign, 1, Some(Shard { index: 2, count: 3 })),
    )
    .unwrap();
    let mixed = [shards[0].clone(), shards[1].clone(), foreign];
    let e = sweep::merge(&mixed, Some(&merged), false).unwrap_err();
    assert!(
        format!("{e:#}").contains("is a shard of another campaign"),
        "{e:#}"
    );

    // Replay run 5 alone: its figures are those of its row, bit for bit.
    let replay = temp("replay");
    let cli = Cli::parse_from([
        "host-sim",
        "run",
        "--campaign",
        &small().display().to_string(),
        "--index",
        "5",
        "--quiet",
        "--no-plots",
        "--out",
        &replay.display().to_string(),
    ]);
    main(cli).unwrap_or_else(|e| panic!("{e:#}"));
    let json: serde_json::Value =
        serde_json::from_str(&read(&replay.join("small_run5.summary.json"))).unwrap();
    let row = &outcome.table.rows[5];
    let figures = json["figures"].as_array().expect("figures");
    assert!(!figures.is_empty());
    for f in figures {
        let key = f["key"].as_str().unwrap();
        assert_eq!(f["value"].as_f64(), row.figure(key), "{key}");
    }
    for dir in [one, two, merged, other_dir, replay].iter().chain(&shards) {
        let _ = std::fs::remove_dir_all(dir);
    }
}

fn refused(campaign_text: &str) -> String {
    let dir = temp("bad");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("bad.toml");
    let text = campaign_text.replace(
        "SCENARIO",
        &format!(
            "{}/scenarios/remus_depth_keeping_waves.toml",
            env!("CARGO_MANIFEST_DIR")
        ),
    );
    std::fs::write(&file, text).unwrap();
    let e = match Campaign::from_file(&file) {
        Ok(_) => panic!("accepted: {campaign_text}"),
        Err(e) => e.chain(),
    };
    let _ = std::fs::remove_dir_all(&dir);
    e
}

#[test]
fn bad_campaign_files_are_refused_with_the_field_and_the_problem() {
    let base = "scenario = \"SCENARIO\"\nruns = 3\nseed = 1\n";
    let cases = [
        ("scenario = \"SCENARIO\"\nruns = [\n", "bad.toml"),
        (
            "scenario = \"SCENARIO\"\nseed = 1\n",
            "field `runs`: required",
        ),
        ("scenario = \"SCENARIO\"\nruns = 0\nseed = 1\n", "must be 1"),
        (
            "scenario = \"SCENARIO\"\nruns = 3\nseed = 1\nrunz = 4\n",
            "unknown field `runz`",
        ),
        (
            "[vary]\n\"environment.wavs.seed\" = { seed = true }\n",
            "field `environment.wavs.seed`",
        ),
        (
            "[vary]\n\"vehicle.mass.mas\" = { uniform = [1.0, 2.0] }\n",
            "field `vehicle.mass.mas`",
        ),
        (
            "[vary]\n\"initial.depth\" = { uniform = [2.0, 1.0] }\n",
            "min 2 > max 1",
        ),
        (
            "[vary]\n\"initial.depth\" = { uniform = [0.5, inf] }\n",
            "finite",
        ),
        (
            "[vary]\n\"initial.depth\" = { normal = { mean = nan, std_dev = 1.0 } }\n",
            "finite",
        ),
        (
            "[vary]\n\"sensors.seed\" = { uniform = [0.0, 1.0] }\n",
            "wrong type",
        ),
        (
            "[set]\n\"fins[9].area\" = 1.0\n",
            "field `set.fins[9].area`",
        ),
        (
            "[set]\n\"vehicle.fins[9].area\" = 1.0\n",
            "`fins` has 4 elements: no [9]",
        ),
        (
            "[set]\nvehicle = \"other.toml\"\n",
            "vehicle file cannot be overridden",
        ),
        (
            "[vary]\n\"duration\" = { uniform = [-3.0, -2.0] }\n",
            "field `duration`",
        ),
    ];
    for (extra, want) in cases {
        let text = if extra.starts_with("scenario") {
            extra.to_owned()
        } else {
            format!("{base}{extra}")
        };
        let e = refused(&text);
        assert!(e.contains(want), "{extra}\n  -> {e}");
    }
}

fn cli_error(args: &[&str]) -> String {
    let cli = Cli::try_parse_from(args).unwrap_or_else(|e| panic!("{e}"));
    format!("{:#}", main(cli).expect_err("refused"))
}

#[test]
fn bad_shard_specs_and_unknown_set_keys_are_refused_by_the_command() {
    let c = small().display().to_string();
    for bad in ["3/2", "0/0", "x"] {
        let e = cli_error(&["host-sim", "sweep", &c, "--shard", bad, "--quiet"]);
        assert!(e.contains("--shard") && e.contains("expected i/N"), "{e}");
    }
    let e = cli_error(&[
        "host-sim",
        "run",
        "remus_depth_step",
        "--set",
        "initial.dept=3",
        "-q",
    ]);
    assert!(
        e.contains("initial.dept") && e.contains("unknown field `dept`"),
        "{e}"
    );
    let e = cli_error(&["host-sim", "run", "--campaign", &c, "--index", "7", "-q"]);
    assert!(e.contains("--index 7") && e.contains("runs 0..7"), "{e}");
}

#[test]
fn a_set_override_changes_the_run_it_names() {
    let out = temp("set");
    let run = |extra: &[&str]| {
        let mut args = vec![
            "host-sim",
            "run",
            "remus_depth_keeping_waves",
            "-q",
            "--no-plots",
            "--out",
        ];
        let o = out.display().to_string();
        args.push(&o);
        args.extend_from_slice(&["--set", "duration=5.0", "--set", "manoeuvre.steady_from=1"]);
        args.extend_from_slice(extra);
        main(Cli::parse_from(args)).unwrap_or_else(|e| panic!("{e:#}"));
        let json: serde_json::Value =
            serde_json::from_str(&read(&out.join("remus_depth_keeping_waves.summary.json")))
                .unwrap();
        assert_eq!(json["duration_s"], 5.0);
        // Compared bit for bit: the runs are deterministic.
        json["figures"][0]["value"].as_f64().unwrap().to_bits()
    };
    let base = run(&[]);
    assert_eq!(base, run(&[]));
    assert_ne!(base, run(&["--set", "environment.waves.seed=12"]));
    assert_ne!(base, run(&["--set", "vehicle.mass.mass=31.5"]));
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn the_log_level_decides_the_per_run_files_and_the_plots_are_drawn() {
    let campaign = Campaign::from_file(&small()).unwrap_or_else(|e| panic!("{}", e.chain()));
    let first = Some(Shard { index: 0, count: 7 });
    let none = temp("log-none");
    sweep::sweep(&campaign, &options(&none, 2, None)).unwrap();
    assert!(
        !none.join("runs").exists(),
        "--log none writes no per-run file"
    );
    let full = temp("log-full");
    let o = Options {
        log: LogLevel::Full,
        plots: true,
        ..options(&full, 1, first)
    };
    sweep::sweep(&campaign, &o).unwrap();
    // 6 s at 100 Hz: the header and 600 ticks; the run's summary beside it.
    assert_eq!(read(&full.join("runs/0.csv")).lines().count(), 601);
    assert!(read(&full.join("runs/0.summary.json")).contains("depth_error_rms_m"));
    for plot in ["figures.svg", "scatter.svg"] {
        let svg = read(&full.join(plot));
        assert!(svg.contains("<svg"), "{plot}");
    }
    assert!(read(&full.join("figures.svg")).contains("depth_error_rms_m"));
    let scatter = read(&full.join("scatter.svg"));
    assert!(scatter.contains("environment.waves.significant_height"));
    assert!(
        !scatter.contains("sensors.seed"),
        "a seed has no scatter panel"
    );
    assert!(full.join("figures.png").exists() && full.join("scatter.png").exists());
    // Nothing is left under a temporary name.
    let temps: Vec<String> = [full.clone(), full.join("runs")]
        .iter()
        .flat_map(|d| std::fs::read_dir(d).unwrap().flatten())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".tmp"))
        .collect();
    assert!(temps.is_empty(), "{temps:?}");
    // A one-process sweep's directory is no shard.
    let e = sweep::merge(std::slice::from_ref(&none), None, false).unwrap_err();
    assert!(
        format!("{e:#}").contains("is not a shard's directory"),
        "{e:#}"
    );
    let _ = std::fs::remove_dir_all(&none);
    let _ = std::fs::remove_dir_all(&full);
}
