//! `cargo xtask setup`: installs what the tests need on a fresh Debian 12 machine.
//!
//! Idempotent: every item is detected first and only what is missing is installed
//! (docs/environment.md says why each item is needed). Runs as root directly, or as a user through `sudo`.
//!
//! | item | why | how |
//! |---|---|---|
//! | rustc-web cargo-web rust-web-src rust-web-clippy | thumbv7em build (and the board's clippy) without a rustup target | apt |
//! | gcc-arm-none-eabi | `arm-none-eabi-ld` / `-size` / `-nm` (MCU and board images) | apt |
//! | can-utils | candump/cansend/cangen: a bus peer we did not write | apt |
//! | linux-image-amd64 busybox-static | the VM's kernel (vcan module) and initramfs | apt, no recommends |
//! | qemu-system-arm qemu-system-x86 | the MCU emulator and the VM | apt, bookworm-backports |
//! | virtme-ng python-can | `vng`; an independent Python bus peer | pip |
//! | mcap mcap-ros2-support | an independent reader of `host-sim run --log mcap` files | pip |
//! | cantools | decodes a bus capture with only the DBC (`protocol/auv.dbc`) | pip |
//! | defmt-print 1.2.0 | decodes the MCU's defmt log | cargo install into target/tools |
//! | cargo-mutants 27.1.0 | mutation testing of the flight code (`cargo xtask mutants`) | cargo install into target/tools |
//! | slurm-wlm munge | a single-node Slurm for the campaign job array (the `slurm` stage only: [`ensure_slurm`]) | apt, no recommends |

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{Context, Result, bail};
use xshell::{Shell, cmd};

use crate::mutants;
use crate::process::{self, privileged, which};
use crate::repo::Repo;
use crate::toolchain;

/// Debian packages from the main archive.
const APT_PACKAGES: &[&str] = &["gcc-arm-none-eabi", "can-utils"];
/// Debian's Rust, only needed where rustup has no thumbv7em target.
const APT_RUST_PACKAGES: &[&str] = &["rustc-web", "cargo-web", "rust-web-src", "rust-web-clippy"];
/// The VM's kernel and the busybox virtme-ng builds its initramfs from.
const APT_NO_RECOMMENDS: &[&str] = &["linux-image-amd64", "busybox-static"];
/// QEMU must come from backports (the image's qemu-utils 10 conflicts with bookworm's 7.2).
const APT_BACKPORTS: &[&str] = &["qemu-system-arm", "qemu-system-x86"];
const BACKPORTS_SUITE: &str = "bookworm-backports";
const BACKPORTS_FILE: &str = "/etc/apt/sources.list.d/backports.sources";
const BACKPORTS_SOURCE: &str = "\
Types: deb
URIs: http://deb.debian.org/debian
Suites: bookworm-backports
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
";
/// PyPI packages, pinned to the versions the HIL suite is run with.
const PIP_PACKAGES: &[&str] = &[
    "virtme-ng==1.42",
    "python-can==4.6.1",
    "mcap==1.6.0",
    "mcap-ros2-support==0.6.0",
    // Decodes a capture with only the DBC (tests/tests/dbc_capture.rs).
    "cantools==45.1.0",
];
/// The defmt decoder, built once into `target/tools`.
const DEFMT_PRINT_VERSION: &str = "1.2.0";

/// What `setup` found or installed; later stages use these paths.
pub struct Tools {
    /// `vng` (virtme-ng).
    pub vng: PathBuf,
    /// The Python interpreter that imports `can` (python-can).
    pub python: PathBuf,
}

/// Slurm's controller and node daemons, its client commands and munge (the `slurm` stage).
const APT_SLURM: &[&str] = &["slurm-wlm", "munge"];

/// Installs Slurm and munge if missing (only the `slurm` stage needs them).
pub fn ensure_slurm() -> Result<()> {
    let mut apt = Apt::default();
    apt.require(APT_SLURM, AptSource::NoRecommends);
    apt.install()
}

/// Detects everything and installs what is missing.
pub fn run(repo: &Repo) -> Result<Tools> {
    let mut apt = Apt::default();
    apt.require(APT_PACKAGES, AptSource::Main);
    if toolchain::rustup_has_thumb_target() {
        println!("setup: rustup has thumbv7em-none-eabihf: Debian's Rust is not needed");
    } else {
        apt.require(APT_RUST_PACKAGES, AptSource::Main);
    }
    apt.require(APT_NO_RECOMMENDS, AptSource::NoRecommends);
    apt.require(APT_BACKPORTS, AptSource::Backports);
    apt.install()?;

    let python = ensure_pip_packages()?;
    let vng = find_vng(&python).context("`vng` not found after installing virtme-ng")?;
    println!("setup: vng            present ({})", vng.display());
    ensure_defmt_print(repo)?;
    ensure_cargo_mutants(repo)?;
    verify_installed()?;
    Ok(Tools { vng, python })
}

/// The Python `setup` installed the pip packages for (python-can, mcap, cantools).
///
/// # Errors
/// It is not installed: run `cargo xtask setup`.
pub fn find_python() -> Result<PathBuf> {
    python_with_can()?
        .context("python-can, mcap or cantools is not installed: run `cargo xtask setup`")
}

/// Only finds the tools (no installation): for commands other than `setup`/`ci`.
pub fn find(repo: &Repo) -> Result<Tools> {
    let python =
        python_with_can()?.context("python-can is not installed: run `cargo xtask setup`")?;
    let vng = find_vng(&python).context("`vng` is not installed: run `cargo xtask setup`")?;
    find_defmt_print(repo)?;
    Ok(Tools { vng, python })
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum AptSource {
    Main,
    NoRecommends,
    Backports,
}

#[derive(Default)]
struct Apt {
    missing: Vec<(&'static str, AptSource)>,
}

impl Apt {
    fn require(&mut self, packages: &[&'static str], source: AptSource) {
        for package in packages {
            match installed_version(package) {
                Some(version) => println!("setup: {package:<16} present ({version})"),
                None => {
                    println!("setup: {package:<16} missing: will install");
                    self.missing.push((package, source));
                }
            }
        }
    }

    fn install(&self) -> Result<()> {
        if self.missing.is_empty() {
            return Ok(());
        }
        ensure_bookworm()?;
        if self
            .missing
            .iter()
            .any(|(_, source)| *source == AptSource::Backports)
        {
            ensure_backports_source()?;
        }
        apt_get(&["update"])?;
        for source in [
            AptSource::Main,
            AptSource::NoRecommends,
            AptSource::Backports,
        ] {
            let packages: Vec<&str> = self
                .missing
                .iter()
                .filter(|(_, s)| *s == source)
                .map(|(package, _)| *package)
                .collect();
            if packages.is_empty() {
                continue;
            }
            let mut args = vec!["install", "-y"];
            match source {
                AptSource::Main => {}
                AptSource::NoRecommends => args.push("--no-install-recommends"),
                AptSource::Backports => args.extend(["-t", BACKPORTS_SUITE]),
            }
            args.extend(packages);
            apt_get(&args)?;
        }
        Ok(())
    }
}

/// `dpkg-query`'s version when the package is installed.
fn installed_version(package: &str) -> Option<String> {
    let output = Command::new("dpkg-query")
        .args(["-W", "-f=${Status}\t${Version}", package])
        .output()
        .ok()?;
    let text = String::from_utf8_lossy(&output.stdout);
    let (status, version) = text.split_once('\t')?;
    (output.status.success() && status == "install ok installed").then(|| version.to_owned())
}

fn apt_get(args: &[&str]) -> Result<()> {
    let sh = Shell::new()?;
    // `env VAR=..` so the variable survives sudo.
    let (program, leading) = process::as_root("env")?;
    cmd!(
        sh,
        "{program} {leading...} DEBIAN_FRONTEND=noninteractive apt-get {args...}"
    )
    .run()?;
    Ok(())
}

fn ensure_bookworm() -> Result<()> {
    let release = std::fs::read_to_string("/etc/os-release").unwrap_or_default();
    if !release
        .lines()
        .any(|line| line == "VERSION_CODENAME=bookworm")
    {
        bail!(
            "packages are missing and this is not Debian 12 (bookworm): install the \
             equivalents of the missing packages listed above by hand"
        );
    }
    Ok(())
}

/// Adds the backports source unless some apt source already names the suite.
fn ensure_backports_source() -> Result<()> {
    let mut sources = vec![PathBuf::from("/etc/apt/sources.list")];
    if let Ok(entries) = std::fs::read_dir("/etc/apt/sources.list.d") {
        sources.extend(entries.filter_map(|entry| entry.ok().map(|entry| entry.path())));
    }
    let configured = sources.iter().any(|path| {
        let enabled = path
            .extension()
            .is_some_and(|extension| extension == "list" || extension == "sources");
        enabled && std::fs::read_to_string(path).is_ok_and(|text| text.contains(BACKPORTS_SUITE))
    });
    if configured {
        println!("setup: apt source for {BACKPORTS_SUITE} present");
        return Ok(());
    }
    println!("setup: writing {BACKPORTS_FILE}");
    let mut tee = privileged("tee")?;
    tee.arg(BACKPORTS_FILE)
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::null());
    process::echo(&tee);
    let mut child = tee.spawn().context("start tee")?;
    {
        use std::io::Write;
        let mut stdin = child.stdin.take().context("tee stdin")?;
        stdin
            .write_all(BACKPORTS_SOURCE.as_bytes())
            .with_context(|| format!("write {BACKPORTS_FILE}"))?;
    }
    if !child.wait().context("wait for tee")?.success() {
        bail!("could not write {BACKPORTS_FILE}");
    }
    Ok(())
}

/// The interpreter (`sys.executable`) of `python3` on PATH if it imports `can` and `virtme`.
fn python_with_can() -> Result<Option<PathBuf>> {
    let output = Command::new("python3")
        .args([
            "-c",
            "import sys, can, virtme_ng, mcap, mcap_ros2, cantools; print(sys.executable)",
        ])
        .output()
        .context("run python3 (is Python 3 installed?)")?;
    let executable = String::from_utf8_lossy(&output.stdout).trim().to_owned();
    Ok((output.status.success() && !executable.is_empty()).then(|| PathBuf::from(executable)))
}

fn ensure_pip_packages() -> Result<PathBuf> {
    if let Some(python) = python_with_can()? {
        println!(
            "setup: virtme-ng, python-can, mcap, cantools present ({})",
            python.display()
        );
        return Ok(python);
    }
    println!("setup: virtme-ng, python-can, mcap or cantools missing: will install with pip");
    let mut options = Vec::new();
    if externally_managed()? {
        // Debian's own python3 refuses pip without this (PEP 668).
        options.push("--break-system-packages");
        if !process::is_root() {
            options.push("--user");
        }
    }
    let sh = Shell::new()?;
    cmd!(sh, "python3 -m pip install {options...} {PIP_PACKAGES...}").run()?;
    python_with_can()?.context(
        "python3 still cannot import can/virtme_ng/mcap/mcap_ros2/cantools after pip install",
    )
}

/// True when python3 is a distribution interpreter marked EXTERNALLY-MANAGED (PEP 668).
fn externally_managed() -> Result<bool> {
    let stdlib = process::stdout_of(Command::new("python3").args([
        "-c",
        "import sysconfig; print(sysconfig.get_path('stdlib'))",
    ]))?;
    Ok(Path::new(&stdlib).join("EXTERNALLY-MANAGED").exists())
}

/// `vng` on PATH, else in the interpreter's script directories (pip may not put them on PATH).
pub fn find_vng(python: &Path) -> Option<PathBuf> {
    if let Some(vng) = which("vng") {
        return Some(vng);
    }
    let dirs = process::stdout_of(Command::new(python).args([
        "-c",
        "import os, sysconfig; print(sysconfig.get_path('scripts')); \
         print(sysconfig.get_path('scripts', os.name + '_user'))",
    ]))
    .ok()?;
    dirs.lines()
        .map(|dir| Path::new(dir).join("vng"))
        .find(|candidate| process::is_executable(candidate))
}

/// The cached `defmt-print`, if it is the pinned version.
pub fn find_defmt_print(repo: &Repo) -> Result<PathBuf> {
    let path = defmt_print_path(repo);
    if !defmt_print_is_current(&path) {
        bail!("defmt-print {DEFMT_PRINT_VERSION} is not installed: run `cargo xtask setup`");
    }
    Ok(path)
}

fn defmt_print_path(repo: &Repo) -> PathBuf {
    repo.tools_dir().join("bin").join("defmt-print")
}

fn defmt_print_is_current(path: &Path) -> bool {
    Command::new(path)
        .arg("--version")
        .output()
        .map(|output| {
            String::from_utf8_lossy(&output.stdout)
                .lines()
                .next()
                .is_some_and(|line| line.trim() == format!("defmt-print {DEFMT_PRINT_VERSION}"))
        })
        .unwrap_or(false)
}

fn ensure_defmt_print(repo: &Repo) -> Result<()> {
    let path = defmt_print_path(repo);
    if defmt_print_is_current(&path) {
        println!("setup: defmt-print      present ({})", path.display());
        return Ok(());
    }
    println!("setup: defmt-print {DEFMT_PRINT_VERSION} missing: cargo install (about 2 min)");
    let sh = Shell::new()?;
    let root = repo.tools_dir();
    cmd!(
        sh,
        "cargo install defmt-print --version {DEFMT_PRINT_VERSION} --locked --root {root}"
    )
    // Build in cargo's temporary directory, not in the caller's target directory.
    .env_remove("CARGO_TARGET_DIR")
    .run()?;
    if !defmt_print_is_current(&path) {
        bail!(
            "{} is not defmt-print {DEFMT_PRINT_VERSION} after cargo install",
            path.display()
        );
    }
    Ok(())
}

fn ensure_cargo_mutants(repo: &Repo) -> Result<()> {
    let version = mutants::CARGO_MUTANTS_VERSION;
    let path = mutants::path(repo);
    if mutants::is_current(&path) {
        println!("setup: cargo-mutants    present ({})", path.display());
        return Ok(());
    }
    println!("setup: cargo-mutants {version} missing: cargo install (about 3 min)");
    let sh = Shell::new()?;
    let root = repo.tools_dir();
    cmd!(
        sh,
        "cargo install cargo-mutants --version {version} --locked --root {root}"
    )
    // Build in cargo's temporary directory, not in the caller's target directory.
    .env_remove("CARGO_TARGET_DIR")
    .run()?;
    if !mutants::is_current(&path) {
        bail!(
            "{} is not cargo-mutants {version} after cargo install",
            path.display()
        );
    }
    Ok(())
}

/// Every command the later stages run must exist now; a missing one fails setup.
fn verify_installed() -> Result<()> {
    let mut commands = vec![
        "arm-none-eabi-ld",
        "arm-none-eabi-size",
        "arm-none-eabi-nm",
        "qemu-system-arm",
        "qemu-system-x86_64",
        "candump",
        "cansend",
        "cangen",
    ];
    if !toolchain::rustup_has_thumb_target() {
        commands.extend(["/usr/bin/cargo", "/usr/bin/rustc"]);
        if !Path::new(toolchain::DEBIAN_RUST_SRC).exists() {
            bail!(
                "rust-web-src is installed but {} is missing",
                toolchain::DEBIAN_RUST_SRC
            );
        }
    }
    // busybox-static installs /bin/busybox (virtme-ng builds the VM's initramfs from it).
    if !["/bin/busybox", "/usr/bin/busybox"]
        .iter()
        .any(|path| process::is_executable(Path::new(path)))
    {
        bail!("busybox is missing after setup (package busybox-static)");
    }
    let missing: Vec<&str> = commands
        .into_iter()
        .filter(|command| {
            if command.starts_with('/') {
                !process::is_executable(Path::new(command))
            } else {
                which(command).is_none()
            }
        })
        .collect();
    if !missing.is_empty() {
        bail!("still missing after setup: {}", missing.join(", "));
    }
    vm_kernel().context("no kernel with the vcan module for the VM")?;
    println!("setup: all tools present");
    Ok(())
}

/// The newest `/boot/vmlinuz-*` whose modules include vcan (the version is found, never
/// hard-coded: it changes with Debian updates).
pub fn vm_kernel() -> Result<PathBuf> {
    let mut candidates: Vec<(Vec<u64>, PathBuf)> = fs::read_dir("/boot")
        .context("read /boot")?
        .filter_map(|entry| entry.ok().map(|entry| entry.path()))
        .filter_map(|path| {
            let name = path.file_name()?.to_str()?;
            let version = name.strip_prefix("vmlinuz-")?.to_owned();
            has_vcan_module(&version).then(|| (version_key(&version), path))
        })
        .collect();
    candidates.sort();
    candidates.pop().map(|(_, path)| path).context(
        "no /boot/vmlinuz-* with a vcan module: install linux-image-amd64 (cargo xtask setup)",
    )
}

fn has_vcan_module(version: &str) -> bool {
    let config = fs::read_to_string(format!("/boot/config-{version}")).unwrap_or_default();
    let configured = config
        .lines()
        .any(|line| line == "CONFIG_CAN_VCAN=m" || line == "CONFIG_CAN_VCAN=y");
    configured && Path::new("/lib/modules").join(version).is_dir()
}

/// "6.1.0-58-amd64" -> [6, 1, 0, 58]: numeric, so 6.10 sorts after 6.9.
fn version_key(version: &str) -> Vec<u64> {
    version
        .split(|c: char| !c.is_ascii_digit())
        .filter_map(|part| part.parse().ok())
        .collect()
}
