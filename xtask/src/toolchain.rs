//! Which Rust toolchain builds for `thumbv7em-none-eabihf` (docs/environment.md).
//!
//! Where rustup has the target installed (a developer workstation), stable cargo builds it.
//! Otherwise Debian's rustc-web/cargo-web (in `/usr/bin`, with the library sources from
//! rust-web-src) build `core` from source: `RUSTC_BOOTSTRAP=1` and `-Zbuild-std=core`.

use std::path::Path;
use std::process::Command;

use anyhow::{Result, bail};
use xshell::{Cmd, Shell, cmd};

/// The MCU target.
pub const THUMB_TARGET: &str = "thumbv7em-none-eabihf";
/// Debian's toolchain.
const DEBIAN_CARGO: &str = "/usr/bin/cargo";
const DEBIAN_RUSTC: &str = "/usr/bin/rustc";
/// rust-web-src puts the library sources here (rustc's sysroot is /usr).
pub const DEBIAN_RUST_SRC: &str = "/usr/lib/rustlib/src/rust/library/core";

/// How to build for the MCU on this machine.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ThumbToolchain {
    /// rustup's stable with the target installed.
    Rustup,
    /// Debian's rustc-web + rust-web-src, building `core` from source.
    DebianBuildStd,
}

impl ThumbToolchain {
    /// Detects the toolchain; fails with what to install when neither is usable.
    pub fn detect() -> Result<Self> {
        if rustup_has_thumb_target() {
            return Ok(Self::Rustup);
        }
        if debian_toolchain_present() {
            return Ok(Self::DebianBuildStd);
        }
        bail!(
            "no toolchain for {THUMB_TARGET}: `rustup target add {THUMB_TARGET}` is not \
             installed and Debian's rustc-web/cargo-web/rust-web-src are missing \
             (run `cargo xtask setup`)"
        )
    }

    /// `cargo <args>` for this toolchain, environment set, in `sh`'s directory.
    pub fn cargo<'a>(self, sh: &'a Shell, args: &[&str]) -> Cmd<'a> {
        match self {
            Self::Rustup => cmd!(sh, "cargo {args...}").env_remove("CARGO_TARGET_DIR"),
            Self::DebianBuildStd => {
                let path = std::env::var("PATH").unwrap_or_default();
                cmd!(sh, "{DEBIAN_CARGO} {args...}")
                    .env("PATH", format!("/usr/bin:{path}"))
                    .env("RUSTC_BOOTSTRAP", "1")
                    .env("RUSTC", DEBIAN_RUSTC)
                    // Set by rustup's proxies when xtask runs under `cargo xtask`.
                    .env_remove("RUSTUP_TOOLCHAIN")
                    .env_remove("RUSTC_WRAPPER")
                    .env_remove("RUSTDOC")
                    .env_remove("CARGO_TARGET_DIR")
            }
        }
    }

    /// `cargo build --release` of the image workspace in `dir`, into `target_dir`.
    pub fn build_release(self, sh: &Shell, dir: &Path, target_dir: &Path) -> Result<()> {
        sh.change_dir(dir);
        self.cargo(sh, &["build", "--release", "--target-dir"])
            .arg(target_dir)
            .run()?;
        Ok(())
    }

    /// Extra arguments for building outside a workspace that configures build-std itself.
    pub fn build_std_args(self) -> &'static [&'static str] {
        match self {
            Self::Rustup => &[],
            Self::DebianBuildStd => &["-Zbuild-std=core"],
        }
    }

    /// For reports.
    pub fn describe(self) -> &'static str {
        match self {
            Self::Rustup => "rustup stable with the thumbv7em-none-eabihf target",
            Self::DebianBuildStd => {
                "Debian rustc-web (/usr/bin/cargo, RUSTC_BOOTSTRAP=1, -Zbuild-std=core)"
            }
        }
    }
}

/// True when `rustup target list --installed` lists the MCU target.
pub fn rustup_has_thumb_target() -> bool {
    Command::new("rustup")
        .args(["target", "list", "--installed"])
        .output()
        .map(|output| {
            output.status.success()
                && String::from_utf8_lossy(&output.stdout)
                    .lines()
                    .any(|line| line.trim() == THUMB_TARGET)
        })
        .unwrap_or(false)
}

/// True when Debian's cargo, rustc and library sources are all installed.
pub fn debian_toolchain_present() -> bool {
    [DEBIAN_CARGO, DEBIAN_RUSTC, DEBIAN_RUST_SRC]
        .iter()
        .all(|path| Path::new(path).exists())
}
