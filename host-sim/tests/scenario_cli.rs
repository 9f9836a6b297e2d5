//! `host-sim run` end to end: every output is written and readable.

use clap::Parser;
use host_sim::cli::{Cli, main};

#[test]
fn run_writes_the_log_the_summary_json_and_both_plots() {
    let dir = std::env::temp_dir().join(format!("host-sim-cli-{}", std::process::id()));
    let cli = Cli::parse_from([
        "host-sim",
        "run",
        "remus_hard_over",
        "--quiet",
        "--out",
        &dir.display().to_string(),
    ]);
    main(cli).unwrap_or_else(|e| panic!("{e:#}"));
    let csv = std::fs::read_to_string(dir.join("remus_hard_over.csv")).expect("csv");
    // Header + one line per tick (40 s at 100 Hz).
    assert_eq!(csv.lines().count(), 1 + 4000);
    assert!(csv.starts_with("tick,time_s,north_m"));
    let json: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("remus_hard_over.summary.json")).expect("json"),
    )
    .expect("valid json");
    let figures = json["figures"].as_array().expect("figures");
    assert!(
        figures
            .iter()
            .any(|f| f["key"] == "yaw_overshoot_deg" && f["value"].is_number()),
        "{json}"
    );
    let png = std::fs::read(dir.join("remus_hard_over.png")).expect("png");
    assert_eq!(png.get(..8), Some(&b"\x89PNG\r\n\x1a\n"[..]));
    let svg = std::fs::read_to_string(dir.join("remus_hard_over.svg")).expect("svg");
    assert!(svg.contains("<svg") && svg.contains("track"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_scenario_that_does_not_exist_is_an_error_naming_it() {
    let cli = Cli::parse_from(["host-sim", "run", "no_such_scenario", "--quiet"]);
    let e = main(cli).expect_err("refused");
    let text = format!("{e:#}");
    assert!(text.contains("no_such_scenario"), "{text}");
    // The OS error is the cause, printed once (not also inside the message).
    assert_eq!(text.matches("(os error 2)").count(), 1, "{text}");
}

#[test]
fn bus_timing_options_without_a_bus_are_refused() {
    for extra in [
        &["--mode", "realtime"][..],
        &["--bus-timeout-ms", "500"][..],
        &["--loss-ticks", "25"][..],
    ] {
        let mut args = vec!["host-sim", "run", "remus_hard_over", "--quiet"];
        args.extend_from_slice(extra);
        let e = Cli::try_parse_from(&args).expect_err("refused");
        assert!(e.to_string().contains("--bus"), "{extra:?}: {e}");
    }
    assert!(Cli::try_parse_from(["host-sim", "run", "remus_hard_over"]).is_ok());
}

#[test]
fn zero_loss_ticks_are_refused_and_a_count_reaches_the_link() {
    let zero = [
        "host-sim",
        "run",
        "remus_hard_over",
        "--bus",
        "vcan0",
        "--loss-ticks",
        "0",
    ];
    assert!(Cli::try_parse_from(zero).is_err());
    let cli = Cli::try_parse_from([
        "host-sim",
        "run",
        "remus_hard_over",
        "--bus",
        "vcan0",
        "--loss-ticks",
        "25",
    ])
    .expect("parsed");
    let host_sim::cli::Command::Run(args) = cli.command else {
        panic!("not a run: {cli:?}");
    };
    assert!(
        matches!(
            args.link.kind(),
            host_sim::link::Kind::Can {
                loss_ticks: Some(25),
                ..
            }
        ),
        "{:?}",
        args.link.kind()
    );
}

#[test]
fn run_without_a_scenario_flies_the_heading_step() {
    let cli = Cli::try_parse_from(["host-sim", "run"]).expect("a scenario by default");
    let host_sim::cli::Command::Run(args) = cli.command else {
        panic!("not a run: {cli:?}");
    };
    assert_eq!(args.scenario, std::path::Path::new("remus_heading_step"));
    assert!(
        host_sim::cli::resolve_scenario(&args.scenario).is_file(),
        "the default scenario exists"
    );
}
