//! Where things are: the repository root, cargo's target directory, the cached tools.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use anyhow::{Context, Result, bail};
use xshell::Shell;

/// The repository, found from xtask's own manifest and checked against the working directory.
pub struct Repo {
    root: PathBuf,
    target_dir: OnceLock<PathBuf>,
}

impl Repo {
    /// The repository root; fails unless the current directory is that root (every path the
    /// commands print and every relative path in the configs assume it).
    pub fn discover() -> Result<Self> {
        let manifest_dir = Path::new(env!("CARGO_MANIFEST_DIR"));
        let root = manifest_dir
            .parent()
            .context("xtask's manifest directory has no parent")?
            .canonicalize()
            .context("canonicalize the repository root")?;
        let cwd = std::env::current_dir()
            .and_then(|dir| dir.canonicalize())
            .context("read the current directory")?;
        if cwd != root {
            bail!(
                "run `cargo xtask` from the repository root {} (current directory: {})",
                root.display(),
                cwd.display()
            );
        }
        Ok(Self {
            root,
            target_dir: OnceLock::new(),
        })
    }

    /// An xshell shell in the repository root (for plain commands; they are echoed).
    pub fn shell(&self) -> Result<Shell> {
        let sh = Shell::new().context("create shell")?;
        sh.change_dir(&self.root);
        Ok(sh)
    }

    /// The repository root.
    pub fn root(&self) -> &Path {
        &self.root
    }

    /// Cargo's target directory for host builds (honours `CARGO_TARGET_DIR`), from
    /// `cargo metadata`.
    pub fn target_dir(&self) -> Result<&Path> {
        if let Some(dir) = self.target_dir.get() {
            return Ok(dir);
        }
        let output = std::process::Command::new("cargo")
            .args([
                "metadata",
                "--format-version",
                "1",
                "--no-deps",
                "--offline",
            ])
            .current_dir(&self.root)
            .output()
            .context("run `cargo metadata`")?;
        if !output.status.success() {
            bail!(
                "`cargo metadata` failed:\n{}",
                String::from_utf8_lossy(&output.stderr)
            );
        }
        let metadata: serde_json::Value =
            serde_json::from_slice(&output.stdout).context("parse `cargo metadata` output")?;
        let dir = metadata
            .get("target_directory")
            .and_then(serde_json::Value::as_str)
            .context("`cargo metadata` has no target_directory")?;
        Ok(self.target_dir.get_or_init(|| PathBuf::from(dir)))
    }

    /// Target directory of the thumbv7em build of the core libraries (kept between runs so
    /// `core` is built once).
    pub fn thumb_core_target_dir(&self) -> Result<PathBuf> {
        Ok(self.target_dir()?.join("thumb-core"))
    }

    /// Target directory of the MCU image (kept between runs).
    pub fn mcu_target_dir(&self) -> Result<PathBuf> {
        Ok(self.target_dir()?.join("mcu"))
    }

    /// The MCU image's workspace.
    pub fn mcu_dir(&self) -> PathBuf {
        self.root.join("firmware").join("mps2-an386")
    }

    /// Target directory of the board image (kept between runs).
    pub fn board_target_dir(&self) -> Result<PathBuf> {
        Ok(self.target_dir()?.join("board"))
    }

    /// The board image's workspace.
    pub fn board_dir(&self) -> PathBuf {
        self.root.join("firmware").join("stm32g474")
    }

    /// Project-local tools built once (`cargo install --root`): `target/tools/bin/...`.
    pub fn tools_dir(&self) -> PathBuf {
        self.root.join("target").join("tools")
    }

    /// Where the HIL suite and `xtask vm` write logs and results (the VM's `--rwdir`).
    pub fn hil_dir(&self, run: &str) -> Result<PathBuf> {
        Ok(self.target_dir()?.join("hil").join(run))
    }
}
