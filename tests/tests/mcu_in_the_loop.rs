//! The flashed binary in the loop: the Cortex-M4 node image under QEMU `mps2-an386` flies
//! the plant over a byte stream, in lock-step, and every log is bit-identical to the
//! in-process run.
//!
//! - every scenario of `host-sim/scenarios/` through `node-semihosting`, and a shortened
//!   heading step through `node-uart` (one byte per QEMU main-loop round trip: slow);
//! - the comparison can fail: the image configured with another preset gives another log,
//!   and the check reports the first line that differs;
//! - faults through the image: sensors that stop trip Failsafe on the same tick as in
//!   process; a corrupt frame and line noise are counted, not applied;
//! - QEMU's lifetime: gone after the run and after an error;
//! - real time: `node-uart` paced by its own timer (SysTick at the control period), QEMU
//!   without `-icount`, the plant on the wall clock: the rate and the overruns are checked,
//!   not the bits.
//!
//! Runs under `cargo xtask mcu loop` (`AUV_MCU_IMAGES`); elsewhere each test says why not.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use auv_core::presets::Preset;
use host_sim::link::qemu::{self, QemuOptions, Transport};
use host_sim::link::{self, FlightComputer, Kind, LinkError, OperatorCommand};
use host_sim::scenario::Scenario;
use integration_tests::mcu::{self, Images};
use integration_tests::scenarios::{HEADING_STEP, HilScenario, first_difference, workspace};
use protocol::{ActuatorFrame, Message, SensorFrame, Status, Transmitter};

/// Every scenario the image can fly: not those with simulated on-board devices
/// (`[onboard]`), which only the node in the simulator's process can read.
fn scenario_files() -> Vec<PathBuf> {
    let dir = workspace().join("host-sim").join("scenarios");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("scenario directory")
        .map(|entry| entry.expect("entry").path())
        .filter(|path| path.extension().is_some_and(|ext| ext == "toml"))
        .filter(|path| load(path).onboard.is_none())
        .collect();
    files.sort();
    files
}

fn options(images: &Images, transport: Transport) -> QemuOptions {
    QemuOptions {
        elf: Some(images.elf(transport.image())),
        transport,
        ..QemuOptions::default()
    }
}

/// A finished run: the CSV log and what the flight computer reported.
struct Flown {
    csv: Vec<u8>,
    records: Vec<host_sim::runner::Record>,
    report: Option<link::FinishReport>,
    status: Option<Status>,
}

fn fly(scenario: &Scenario, computer: &mut dyn FlightComputer) -> Flown {
    let (out, _, report) = host_sim::cli::run_scenario_reported(scenario, computer, false, None)
        .unwrap_or_else(|e| panic!("{}: {e:#}", scenario.path.display()));
    let mut csv = Vec::new();
    host_sim::log::write_csv(&out.records, &mut csv).expect("CSV into memory");
    Flown {
        csv,
        records: out.records,
        report,
        status: computer.status(),
    }
}

fn load(path: &Path) -> Scenario {
    Scenario::from_file(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn in_process(scenario: &Scenario) -> Flown {
    let mut computer = link::open(&Kind::InProcess, scenario.preset, scenario.period).unwrap();
    fly(scenario, computer.as_mut())
}

fn qemu_link(images: &Images, transport: Transport, scenario: &Scenario) -> qemu::QemuLink {
    qemu::open(
        &options(images, transport),
        scenario.preset,
        scenario.period,
    )
    .unwrap_or_else(|e| panic!("{}: {e}", scenario.path.display()))
}

/// The check every run goes through: the same bytes, or the first line that differs.
fn compare(reference: &Flown, run: &Flown) -> Result<(), String> {
    if reference.csv == run.csv {
        Ok(())
    } else {
        Err(first_difference(&reference.csv, &run.csv))
    }
}

#[test]
fn every_scenario_flown_by_the_semihosting_image_is_bit_identical_to_in_process() {
    let Some(images) = mcu::images("every_scenario_semihosting") else {
        return;
    };
    let results = mcu::results_dir("semihosting");
    for path in scenario_files() {
        let scenario = load(&path);
        let name = path.file_stem().unwrap().to_string_lossy().into_owned();
        let reference = in_process(&scenario);
        let started = Instant::now();
        let mut link = qemu_link(&images, Transport::Semihosting, &scenario);
        let pid = link.qemu_pid();
        let run = fly(&scenario, &mut link);
        drop(link);
        if let Err(difference) = compare(&reference, &run) {
            panic!("{name}: the image's log differs from the in-process run at {difference}");
        }
        assert!(
            mcu::process_gone(pid),
            "{name}: QEMU {pid} outlived its link"
        );
        let report = run.report.expect("the image reports at the end of the run");
        std::fs::write(
            results.join(format!("{name}.json")),
            format!("{:#}\n", report.json),
        )
        .unwrap();
        println!(
            "{name}: {} ticks bit-identical in {:.1} s; {}",
            scenario.ticks,
            started.elapsed().as_secs_f64(),
            report.lines.join(";")
        );
    }
}

#[test]
fn the_uart_image_flies_the_heading_step_bit_identical_to_in_process() {
    let Some(images) = mcu::images("uart_heading_step") else {
        return;
    };
    let results = mcu::results_dir("uart");
    // 25 s at 100 Hz: about 30 s of UART traffic.
    let path = HEADING_STEP.write(&results);
    let scenario = load(&path);
    let reference = in_process(&scenario);
    let mut link = qemu_link(&images, Transport::Uart, &scenario);
    let run = fly(&scenario, &mut link);
    drop(link);
    if let Err(difference) = compare(&reference, &run) {
        panic!("UART: the image's log differs from the in-process run at {difference}");
    }
    let report = run.report.expect("report");
    std::fs::write(
        results.join("hil_heading_step.json"),
        format!("{:#}\n", report.json),
    )
    .unwrap();
    println!("uart: {}", report.lines.join(";"));
}

/// The heading step at 25 Hz for 20 s. The emulated UART hands over one byte per QEMU
/// main-loop round trip, and a tick's frames must fit in a period: at 50 Hz they no longer
/// do (sensor frames arrive late, `SENSOR_STALE`). At 25 Hz the bus adds a 40 ms period of
/// delay, so the step overshoots more than at 100 Hz in lock-step (about 8 % against
/// 0.4 %): docs/faults.md row 4.
const REALTIME_HEADING_STEP: HilScenario = HilScenario {
    name: "remus_heading_step_25hz",
    source: "remus_heading_step",
    replace: &[
        ("duration = ", "duration = 20.0"),
        ("control_rate = ", "control_rate = 25.0"),
        ("start = ", "start = 2.0"),
    ],
};

#[test]
fn the_uart_image_paced_by_its_timer_keeps_the_rate_in_real_time() {
    let Some(images) = mcu::images("uart_realtime") else {
        return;
    };
    let results = mcu::results_dir("uart_realtime");
    let scenario = load(&REALTIME_HEADING_STEP.write(&results));
    let options = QemuOptions {
        timing: link::Timing::Realtime,
        ..options(&images, Transport::Uart)
    };
    let mut link = qemu::open(&options, scenario.preset, scenario.period)
        .unwrap_or_else(|e| panic!("real time: {e}"));
    let started = Instant::now();
    let run = fly(&scenario, &mut link);
    let wall = started.elapsed().as_secs_f64();
    drop(link);
    let report = run.report.expect("report");
    std::fs::write(
        results.join("realtime_heading_step.json"),
        format!("{:#}\n", report.json),
    )
    .unwrap();
    println!(
        "uart real time: {}; {wall:.2} s wall",
        report.lines.join(";")
    );
    let number = |key: &str| {
        report.json[key]
            .as_f64()
            .unwrap_or_else(|| panic!("report without {key}: {}", report.json))
    };
    let (steps, periods, overruns) = (number("steps"), number("timer_periods"), number("overruns"));
    let ticks = f64::from(u32::try_from(run.records.len()).unwrap());
    // The image's own timer kept the control rate: as many periods as the plant's ticks on
    // the wall clock (the image boots before tick 0 and ends after the last), one step in
    // each but those skipped after an overrun, and few overruns (each is a host stall in
    // the middle of a step: QEMU's clock is the host's).
    assert!(
        (periods - ticks).abs() <= 0.03 * ticks + 5.0,
        "{periods} timer periods for {ticks} plant ticks"
    );
    assert!(
        steps >= 0.97 * periods && steps <= periods,
        "{steps} steps in {periods} timer periods"
    );
    assert!(overruns <= 0.01 * periods, "{overruns} overruns");
    assert!(
        (wall - 20.0).abs() < 3.0,
        "20 s simulated took {wall:.2} s of wall time"
    );
    // And the image flew the vehicle: armed by the operator, then turned towards 45°.
    let armed = run
        .records
        .iter()
        .position(|r| r.mode == protocol::Mode::Autopilot)
        .expect("the image never reached Autopilot");
    let turned = run.records.iter().skip(armed).any(|r| {
        let heading = r.euler[2].to_degrees();
        r.faults == 0 && (35.0..55.0).contains(&heading)
    });
    assert!(
        turned,
        "the image never turned the vehicle to 45° ± 10° before a fault"
    );
}

#[test]
fn another_configuration_on_the_image_makes_the_comparison_fail() {
    let Some(images) = mcu::images("another_configuration") else {
        return;
    };
    let dir = mcu::results_dir("another_configuration");
    let scenario = load(&HEADING_STEP.write(&dir));
    let reference = in_process(&scenario);
    // The same scenario and preset, the image booted with a control period 1 % long: its
    // dt, and so every integrator, differs in the last bits (the vehicle still flies).
    let mut link = qemu::open(
        &options(&images, Transport::Semihosting),
        scenario.preset,
        scenario.period * 1.01,
    )
    .unwrap();
    let run = fly(&scenario, &mut link);
    let difference = compare(&reference, &run).expect_err("another period, another log");
    assert!(difference.starts_with("line "), "{difference}");
    println!("another period: the check reports {difference}");
}

/// Passes `None` for the sensor frame from `from` on: the sensors stop.
struct SensorsStop<F> {
    inner: F,
    from: u32,
}

impl<F: FlightComputer> FlightComputer for SensorsStop<F> {
    fn exchange(
        &mut self,
        tick: u32,
        sensor: Option<&SensorFrame>,
        operator: &[OperatorCommand],
    ) -> Result<ActuatorFrame, LinkError> {
        let sensor = if tick >= self.from { None } else { sensor };
        self.inner.exchange(tick, sensor, operator)
    }

    fn status(&self) -> Option<Status> {
        self.inner.status()
    }

    fn describe(&self) -> String {
        self.inner.describe()
    }

    fn finish(&mut self) -> Result<Option<link::FinishReport>, LinkError> {
        self.inner.finish()
    }
}

fn first_failsafe(records: &[host_sim::runner::Record]) -> Option<u32> {
    records
        .iter()
        .find(|record| record.mode == protocol::Mode::Failsafe)
        .map(|record| record.tick)
}

#[test]
fn sensors_that_stop_trip_failsafe_on_the_same_tick_as_in_process() {
    let Some(images) = mcu::images("sensors_stop") else {
        return;
    };
    let dir = mcu::results_dir("sensors_stop");
    let scenario = load(&HEADING_STEP.write(&dir));
    let from = 1000;
    let mut reference = SensorsStop {
        inner: link::InProcess::new(scenario.preset, scenario.period).unwrap(),
        from,
    };
    let reference = fly(&scenario, &mut reference);
    let mut image = SensorsStop {
        inner: qemu_link(&images, Transport::Semihosting, &scenario),
        from,
    };
    let run = fly(&scenario, &mut image);
    let tripped = first_failsafe(&reference.records).expect("in process: Failsafe");
    assert_eq!(first_failsafe(&run.records), Some(tripped));
    // Stream lost on the 3rd missing sample (the node's rule): within a few ticks.
    assert!(
        (from..from + 5).contains(&tripped),
        "Failsafe at tick {tripped}, sensors stopped at {from}"
    );
    if let Err(difference) = compare(&reference, &run) {
        panic!("the image's log differs from the in-process run at {difference}");
    }
    println!("sensors stopped at tick {from}: Failsafe at tick {tripped} in both");
}

/// Before the exchange of tick `at`: a copy of a valid sensor frame with one payload bit
/// flipped, then line noise that is no packet at all.
struct Corrupting {
    inner: qemu::QemuLink,
    at: u32,
}

impl FlightComputer for Corrupting {
    fn exchange(
        &mut self,
        tick: u32,
        sensor: Option<&SensorFrame>,
        operator: &[OperatorCommand],
    ) -> Result<ActuatorFrame, LinkError> {
        if tick == self.at {
            let forged = SensorFrame {
                tick: tick + 1000,
                depth: 99.0,
                ..sensor.copied().unwrap_or_default()
            };
            let frame = Transmitter::new().encode(&Message::Sensor(forged)).unwrap();
            let mut payload = frame.payload().to_vec();
            payload[3] ^= 0x10;
            let corrupt = protocol::Frame::new(frame.id(), &payload).unwrap();
            let bus = self.inner.link_mut().bus_mut();
            auv_bus::Bus::send(bus, &corrupt).unwrap();
            bus.write_raw(&[0x07, 0x42, 0x42, 0x00]).unwrap();
        }
        self.inner.exchange(tick, sensor, operator)
    }

    fn status(&self) -> Option<Status> {
        self.inner.status()
    }

    fn describe(&self) -> String {
        self.inner.describe()
    }

    fn finish(&mut self) -> Result<Option<link::FinishReport>, LinkError> {
        self.inner.finish()
    }
}

#[test]
fn a_corrupt_frame_and_line_noise_are_counted_not_applied() {
    let Some(images) = mcu::images("corrupt_frame") else {
        return;
    };
    let dir = mcu::results_dir("corrupt_frame");
    let scenario = load(&HEADING_STEP.write(&dir));
    let reference = in_process(&scenario);
    let mut image = Corrupting {
        inner: qemu_link(&images, Transport::Semihosting, &scenario),
        at: 700,
    };
    let run = fly(&scenario, &mut image);
    if let Err(difference) = compare(&reference, &run) {
        panic!("a corrupt frame changed the flight: {difference}");
    }
    let status = run.status.expect("status");
    assert_eq!(
        status.link.errors, 1,
        "E2E errors in the image's Status: {status:?}"
    );
    assert_eq!(status.link.ignored, 1, "stream packets refused: {status:?}");
    let json = &run.report.expect("report").json;
    assert_eq!(json["stream_errors"], 1, "{json}");
    println!("corrupt frame: counted ({:?}), not applied", status.link);
}

#[test]
fn qemu_is_gone_after_a_failed_boot() {
    let Some(images) = mcu::images("failed_boot") else {
        return;
    };
    // Real time over semihosting is refused before QEMU starts; a period the node refuses
    // (2 s) is refused by the image, and QEMU goes with the error.
    let error = qemu::open(
        &options(&images, Transport::Semihosting),
        Preset::Remus100,
        2.0,
    )
    .err()
    .expect("refused");
    assert!(error.to_string().contains("Period"), "{error}");
    let before = mcu::children(std::process::id());
    assert!(
        before.iter().all(|pid| mcu::process_gone(*pid)),
        "children left: {before:?}"
    );
}

#[test]
fn a_missing_qemu_is_a_clear_error() {
    let options = QemuOptions {
        elf: Some(PathBuf::from("/nonexistent/node-semihosting")),
        qemu: "qemu-system-arm-that-is-not-installed".into(),
        ..QemuOptions::default()
    };
    let started = Instant::now();
    let error = qemu::open(&options, Preset::Remus100, 0.01)
        .err()
        .expect("no QEMU");
    let message = error.to_string();
    assert!(message.contains("not found"), "{message}");
    assert!(message.contains("qemu-system-arm"), "{message}");
    assert!(started.elapsed() < Duration::from_secs(5));
}

#[test]
fn qemu_dies_with_a_simulator_killed_mid_run() {
    let Some(images) = mcu::images("killed_simulator") else {
        return;
    };
    let dir = mcu::results_dir("killed_simulator");
    // Over the UART: the image cannot see its peer go (a UART has no end of file; the
    // semihosting image would also stop at its FIFO's end of file), so only the kernel's
    // parent-death signal ends QEMU.
    let elf = images.elf(Transport::Uart.image());
    // The longest scenario (15 simulated minutes): still running when it is killed.
    let mut simulator = std::process::Command::new(integration_tests::hil::bin("host-sim"))
        .arg("run")
        .arg("remus_spiral")
        .arg("--bus")
        .arg(format!("qemu:{}", elf.display()))
        .args(["--qemu-transport", "uart"])
        .arg("--out")
        .arg(&dir)
        .args(["--no-plots", "--quiet"])
        .spawn()
        .expect("start host-sim");
    let started = Instant::now();
    let qemu = loop {
        let found = mcu::children(simulator.id()).into_iter().find(|pid| {
            std::fs::read_to_string(format!("/proc/{pid}/comm"))
                .is_ok_and(|comm| comm.starts_with("qemu"))
        });
        if let Some(pid) = found {
            break pid;
        }
        assert!(
            started.elapsed() < Duration::from_secs(60),
            "host-sim started no QEMU within 60 s"
        );
        std::thread::sleep(Duration::from_millis(20));
    };
    // Let the run get going (past the boot: the image answered the configuration), then
    // SIGKILL: no destructor runs, only the kernel can help.
    let simulator_pid = simulator.id();
    while !run_dirs_of(simulator_pid).is_empty() && started.elapsed() < Duration::from_secs(60) {
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(Duration::from_secs(1));
    simulator.kill().expect("kill host-sim");
    simulator.wait().expect("reap host-sim");
    let killed = Instant::now();
    while !mcu::process_gone(qemu) {
        assert!(
            killed.elapsed() < Duration::from_secs(5),
            "QEMU {qemu} outlived the killed simulator by 5 s"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    // Its working directory (FIFOs or socket, QEMU's stderr) went when the stream opened.
    assert_eq!(
        run_dirs_of(simulator_pid),
        Vec::<PathBuf>::new(),
        "the killed simulator left QEMU's working directory"
    );
    println!(
        "killed simulator: QEMU {qemu} gone {} ms later, no directory left",
        killed.elapsed().as_millis()
    );
}

/// QEMU working directories (`auv-qemu-<pid>-<n>`) of simulator `pid`.
fn run_dirs_of(pid: u32) -> Vec<PathBuf> {
    let prefix = format!("auv-qemu-{pid}-");
    std::fs::read_dir(std::env::temp_dir())
        .map(|entries| {
            entries
                .flatten()
                .filter(|entry| entry.file_name().to_string_lossy().starts_with(&prefix))
                .map(|entry| entry.path())
                .collect()
        })
        .unwrap_or_default()
}

#[test]
fn qemus_working_directory_is_gone_once_the_stream_is_open() {
    let Some(images) = mcu::images("working_directory") else {
        return;
    };
    let dir = mcu::results_dir("working_directory");
    let scenario = load(&HEADING_STEP.write(&dir));
    for transport in [Transport::Semihosting, Transport::Uart] {
        let link = qemu_link(&images, transport, &scenario);
        assert!(
            !link.work_dir().exists(),
            "{transport:?}: {} still there while the run goes on",
            link.work_dir().display()
        );
    }
}
