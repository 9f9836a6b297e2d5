//! A wrong scenario file is refused with an error that names the file, the field and what is
//! wrong.

use host_sim::FileError;
use host_sim::scenario::Scenario;
use std::path::{Path, PathBuf};

/// A valid scenario; each test breaks one thing.
const GOOD: &str = r#"
name = "test"
vehicle = "../vehicles/remus100.toml"
preset = "remus100"
duration = 20.0
control_rate = 100.0
plant_step = 0.01

[initial]
depth = 10.0
speed = 1.5
rpm = "trim"

[manoeuvre]
kind = "turning_circle"
start = 5.0
rudder_deg = 4.0
"#;

/// Where the text pretends to live: the crate's scenario directory, so the vehicle path
/// resolves.
fn path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios")
        .join("broken_for_test.toml")
}

fn load(text: &str) -> Result<Scenario, FileError> {
    Scenario::from_toml_str(text, &path())
}

fn error(text: &str) -> String {
    match load(text) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => {
            // With its causes, as `host-sim` prints it.
            let m = e.chain();
            assert!(
                m.contains("broken_for_test.toml"),
                "the message does not name the file: {m}"
            );
            m
        }
    }
}

#[test]
fn the_valid_base_scenario_loads() {
    let s = load(GOOD).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((s.ticks, s.substeps), (2000, 1));
}

#[test]
fn a_misspelt_field_is_named() {
    let m = error(&GOOD.replace("duration", "duraton"));
    assert!(m.contains("duraton"), "{m}");
}

#[test]
fn a_wrong_type_names_the_line_and_the_expected_type() {
    let m = error(&GOOD.replace("duration = 20.0", "duration = \"long\""));
    assert!(m.contains("duration") && m.contains("line"), "{m}");
}

#[test]
fn a_missing_section_is_named() {
    let text = GOOD.split("[manoeuvre]").next().unwrap_or_default();
    let m = error(text);
    assert!(m.contains("manoeuvre"), "{m}");
}

#[test]
fn a_plant_step_that_does_not_divide_the_control_period_is_refused() {
    let e = load(&GOOD.replace("plant_step = 0.01", "plant_step = 0.003")).expect_err("refused");
    assert_eq!(e.field(), Some("plant_step"), "{e}");
    assert!(e.to_string().contains("integer multiple"), "{e}");
}

#[test]
fn an_unknown_preset_lists_the_known_ones() {
    let m = error(&GOOD.replace("preset = \"remus100\"", "preset = \"remus600\""));
    assert!(m.contains("`preset`") && m.contains("mun_explorer"), "{m}");
}

#[test]
fn a_rudder_beyond_the_fin_limit_is_refused_with_the_limit() {
    let e = load(&GOOD.replace("rudder_deg = 4.0", "rudder_deg = 20.0")).expect_err("refused");
    assert_eq!(e.field(), Some("manoeuvre.rudder_deg"), "{e}");
    assert!(e.to_string().contains("13.6"), "{e}");
}

#[test]
fn a_zigzag_needs_its_rudder() {
    let text = GOOD
        .replace("kind = \"turning_circle\"", "kind = \"zigzag\"")
        .replace("rudder_deg = 4.0", "");
    let e = load(&text).expect_err("refused");
    assert_eq!(e.field(), Some("manoeuvre.rudder_deg"), "{e}");
}

#[test]
fn an_event_after_the_end_is_named_by_its_index() {
    let text = format!(
        "{GOOD}\n[[events]]\ntime = 5.0\nmode = \"idle\"\n\n[[events]]\ntime = 99.0\nmode = \"idle\"\n"
    );
    let e = load(&text).expect_err("refused");
    assert_eq!(e.field(), Some("events[1].time"), "{e}");
}

#[test]
fn a_missing_vehicle_file_names_both_files() {
    let m = error(&GOOD.replace("remus100.toml", "remus200.toml"));
    assert!(
        m.contains("remus200.toml") && m.contains("`vehicle`"),
        "{m}"
    );
}

#[test]
fn a_broken_vehicle_file_reports_the_vehicle_field() {
    let dir = std::env::temp_dir().join(format!("host-sim-scenario-errors-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let original = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("vehicles/remus100.toml"),
    )
    .expect("vehicle");
    std::fs::write(
        dir.join("bad.toml"),
        original.replace("mass = 30.5", "mass = -30.5"),
    )
    .expect("write");
    let text = GOOD.replace(
        "../vehicles/remus100.toml",
        &dir.join("bad.toml").display().to_string(),
    );
    let m = error(&text);
    let _ = std::fs::remove_dir_all(&dir);
    assert!(m.contains("bad.toml") && m.contains("mass"), "{m}");
}

#[test]
fn a_field_of_another_manoeuvre_is_named() {
    // `rudder_deg` belongs to the turning circle, not to a heading step.
    let text = GOOD
        .replace("kind = \"turning_circle\"", "kind = \"step\"")
        .replace("rudder_deg = 4.0", "heading_deg = 30.0\nrudder_deg = 4.0");
    let m = error(&text);
    assert!(
        m.contains("unknown field `rudder_deg`") && m.contains("heading_deg"),
        "{m}"
    );
}

#[test]
fn an_unknown_manoeuvre_kind_lists_the_known_ones() {
    let m = error(&GOOD.replace("kind = \"turning_circle\"", "kind = \"loop\""));
    assert!(
        m.contains("loop") && m.contains("zigzag") && m.contains("depth_keeping"),
        "{m}"
    );
}

#[test]
fn a_plant_step_a_million_times_shorter_than_the_period_is_refused() {
    // 0.01 s / 1e-9 s = 1e7 substeps per tick: not silently cut to a million.
    let e = load(&GOOD.replace("plant_step = 0.01", "plant_step = 1e-9")).expect_err("refused");
    assert_eq!(e.field(), Some("plant_step"), "{e}");
}

#[test]
fn a_duration_shorter_than_one_control_period_is_refused() {
    // 0.001 Hz: one tick would last 1000 s, not the 20 s asked for.
    let e =
        load(&GOOD.replace("control_rate = 100.0", "control_rate = 0.001")).expect_err("refused");
    assert_eq!(e.field(), Some("duration"), "{e}");
}

#[test]
fn a_duration_that_is_not_a_whole_number_of_ticks_is_refused() {
    let e = load(&GOOD.replace("duration = 20.0", "duration = 20.005")).expect_err("refused");
    assert_eq!(e.field(), Some("duration"), "{e}");
    assert!(e.to_string().contains("20.005"), "{e}");
}

#[test]
fn an_event_after_the_last_tick_is_refused_by_name() {
    // 250 Hz for 2.004 s: ticks at 0 .. 2.000 s; an event at 2.002 s would never be applied.
    let text = GOOD
        .replace("control_rate = 100.0", "control_rate = 250.0")
        .replace("plant_step = 0.01", "plant_step = 0.004")
        .replace("duration = 20.0", "duration = 2.004")
        .replace("start = 5.0", "start = 1.0");
    let text = format!("{text}\n[[events]]\ntime = 2.002\nmode = \"idle\"\n");
    let e = load(&text).expect_err("refused");
    assert_eq!(e.field(), Some("events[0].time"), "{e}");
}

#[test]
fn an_actuator_fault_after_the_last_tick_is_refused_by_name() {
    let text = GOOD
        .replace("control_rate = 100.0", "control_rate = 250.0")
        .replace("plant_step = 0.01", "plant_step = 0.004")
        .replace("duration = 20.0", "duration = 2.004")
        .replace("start = 5.0", "start = 1.0");
    let text = format!("{text}\n[[actuator_faults]]\ntime = 2.002\njam = \"shaft\"\n");
    let e = load(&text).expect_err("refused");
    assert_eq!(e.field(), Some("actuator_faults[0].time"), "{e}");
}

#[test]
fn a_time_between_ticks_is_applied_at_the_next_one_with_a_warning() {
    let text = format!("{GOOD}\n[[events]]\ntime = 5.005\nmode = \"idle\"\n");
    let s = load(&text).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.events[0].tick, 501);
    assert!(
        s.warnings.iter().any(|w| w.contains("events[0].time")),
        "{:?}",
        s.warnings
    );
}

#[test]
fn a_vehicle_flown_with_another_vehicle_s_preset_is_refused() {
    // The MUN Explorer (4.5 m, X tail and bow planes) with the REMUS 100 preset (1.33 m).
    let m = error(&GOOD.replace("remus100.toml", "mun_explorer.toml"));
    assert!(
        m.contains("`preset`") && m.contains("4.5") && m.contains("1.33"),
        "{m}"
    );
}

#[test]
fn a_fin_on_a_surface_the_preset_does_not_command_is_named_in_a_warning() {
    // REMUS with a bow-plane fin on surface 4: the REMUS preset's tail has no surface 4.
    let dir = std::env::temp_dir().join(format!("host-sim-surface-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let original = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("vehicles/remus100.toml"),
    )
    .expect("vehicle");
    let fin = "[[fins]]\nname = \"bow\"\nsurface = 4\nx = 0.3\nradius = 0.1\n\
               hull_angle_deg = 90.0\narea = 0.005\n\
               lift = { kind = \"linear\", slope = 3.0, stall_angle_deg = 20.0, \
               stall_width_deg = 2.0 }\n\n";
    let text = original.replacen(
        "# Fossen's remus100.py propeller",
        &format!("{fin}# Fossen's remus100.py propeller"),
        1,
    );
    std::fs::write(dir.join("remus_bow.toml"), text).expect("write");
    let scenario = GOOD.replace(
        "../vehicles/remus100.toml",
        &dir.join("remus_bow.toml").display().to_string(),
    );
    let s = load(&scenario);
    let _ = std::fs::remove_dir_all(&dir);
    let s = s.unwrap_or_else(|e| panic!("{e}"));
    assert!(
        s.warnings
            .iter()
            .any(|w| w.contains("surface 4") && w.contains("`bow`")),
        "{:?}",
        s.warnings
    );
}

#[test]
fn a_surface_the_preset_commands_but_the_vehicle_lacks_is_refused() {
    // The generic torpedo's preset commands its four tail fins; this copy has three.
    let dir = std::env::temp_dir().join(format!("host-sim-no-fin-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let original = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("vehicles/generic_torpedo.toml"),
    )
    .expect("vehicle");
    let start = original
        .find("[[fins]]\nname = \"port\"")
        .expect("port fin");
    let end = start + original[start..].find("\n\n").expect("end of the fin");
    let text = format!("{}{}", &original[..start], &original[end..]);
    std::fs::write(dir.join("three_fins.toml"), text).expect("write");
    let scenario = GOOD
        .replace(
            "../vehicles/remus100.toml",
            &dir.join("three_fins.toml").display().to_string(),
        )
        .replace("preset = \"remus100\"", "preset = \"generic_torpedo\"");
    let e = load(&scenario).expect_err("refused");
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(e.field(), Some("preset"), "{e}");
    assert!(e.to_string().contains("surface 3"), "{e}");
}

#[test]
fn onboard_fins_must_be_can_or_pwm_and_pwm_needs_every_calibration() {
    let m = error(&format!("{GOOD}\n[onboard]\nfins = \"servo\"\n"));
    assert!(m.contains("onboard.fins") && m.contains("\"pwm\""), "{m}");
    let s = load(&format!("{GOOD}\n[onboard]\nfins = \"pwm\"\n")).unwrap_or_else(|e| panic!("{e}"));
    assert!(s.onboard.and_then(|o| o.spec.fins).is_some());
    // The generic torpedo's file has no [[fin_pwm]].
    let torpedo = GOOD
        .replace("remus100.toml", "generic_torpedo.toml")
        .replace("preset = \"remus100\"", "preset = \"generic_torpedo\"");
    let m = error(&format!("{torpedo}\n[onboard]\nfins = \"pwm\"\n"));
    assert!(m.contains("[[fin_pwm]]") && m.contains("surface 0"), "{m}");
    assert!(load(&format!("{torpedo}\n[onboard]\nfins = \"can\"\n")).is_ok());
    let m = error(&format!(
        "{GOOD}\n[onboard]\nfins = \"pwm\"\npwm_max_duty = 0\n"
    ));
    assert!(m.contains("onboard.pwm_max_duty"), "{m}");
}
