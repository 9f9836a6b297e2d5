//! The board image (`firmware/stm32g474`): build, and its flash and RAM against budgets.
//!
//! Nothing here runs the image (no STM32G474 is attached and QEMU emulates none): the stage
//! builds it with the same toolchain as the MCU images and checks, from the ELF alone,
//!
//! - flash = text + data ≤ [`FLASH_BUDGET_BYTES`];
//! - RAM = data + bss + the stack reserve ≤ [`RAM_BUDGET_BYTES`]. The stack figure is the
//!   reserve `memory.x` declares (`_stack_reserve`) and the linker asserts is free: a
//!   budget, not a measurement (the image logs its painted high-water mark over RTT when it
//!   runs on a board);
//! - no section lies in the parameter pages (`__params_start`..`__params_end`);
//!
//! and compares the figures with `ci/expected/board/sizes.txt`. The CI stage first runs
//! clippy on the image's workspace with warnings denied ([`clippy`]: the root workspace's
//! clippy stage does not reach it).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use xshell::{Shell, cmd};

use crate::expected;
use crate::mcu::Sizes;
use crate::repo::Repo;
use crate::toolchain::{THUMB_TARGET, ThumbToolchain};

/// The image's binary name.
const IMAGE: &str = "board";
/// Flash budget (text + data): a quarter of the part's 512 KiB.
const FLASH_BUDGET_BYTES: u64 = 128 * 1024;
/// RAM budget (data + bss + stack reserve): a quarter of the part's 128 KiB.
const RAM_BUDGET_BYTES: u64 = 32 * 1024;

/// What the ELF says.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Figures {
    text: u64,
    data: u64,
    bss: u64,
    stack_reserve: u64,
    stack_free: u64,
    params_start: u64,
    params_end: u64,
}

impl Figures {
    const fn flash(&self) -> u64 {
        self.text + self.data
    }

    const fn ram(&self) -> u64 {
        self.data + self.bss + self.stack_reserve
    }

    fn lines(&self) -> String {
        format!(
            "board text {} data {} bss {} stack-reserve {}\nboard flash {} ram {}\n\
             params {:#010x}..{:#010x}\n",
            self.text,
            self.data,
            self.bss,
            self.stack_reserve,
            self.flash(),
            self.ram(),
            self.params_start,
            self.params_end
        )
    }
}

/// Builds the image (release); returns its ELF.
pub fn build(repo: &Repo) -> Result<PathBuf> {
    let toolchain = ThumbToolchain::detect()?;
    println!("board: image with {}", toolchain.describe());
    let target_dir = repo.board_target_dir()?;
    let sh = repo.shell()?;
    sh.change_dir(repo.board_dir());
    // Panic locations put source paths into flash: mapped to fixed names, the image (and
    // ci/expected/board/sizes.txt) does not depend on where the checkout or the cargo
    // registry lives.
    let cargo_home = std::env::var("CARGO_HOME")
        .map(PathBuf::from)
        .or_else(|_| std::env::var("HOME").map(|home| PathBuf::from(home).join(".cargo")))
        .context("neither CARGO_HOME nor HOME is set")?;
    let remap = format!(
        "target.{THUMB_TARGET}.rustflags=[\"--remap-path-prefix={}=/auv\", \
         \"--remap-path-prefix={}=/cargo\"]",
        repo.root().display(),
        cargo_home.display()
    );
    toolchain
        .cargo(&sh, &["build", "--release", "--target-dir"])
        .arg(&target_dir)
        .arg("--config")
        .arg(remap)
        .run()?;
    let elf = target_dir.join(THUMB_TARGET).join("release").join(IMAGE);
    if !elf.is_file() {
        bail!("the build did not produce {}", elf.display());
    }
    Ok(elf)
}

/// Fails when the image holds the checkout's own path: its size (the expected figures)
/// would then depend on where the repository was cloned.
fn refuse_checkout_paths(repo: &Repo, elf: &Path) -> Result<()> {
    let bytes = std::fs::read(elf).with_context(|| format!("read {}", elf.display()))?;
    let root = repo.root().display().to_string();
    if contains(&bytes, root.as_bytes()) {
        bail!(
            "{} holds the path {root}: the build's --remap-path-prefix did not apply",
            elf.display()
        );
    }
    Ok(())
}

fn contains(haystack: &[u8], needle: &[u8]) -> bool {
    !needle.is_empty() && haystack.windows(needle.len()).any(|w| w == needle)
}

/// `board build`: builds, prints the figures, fails over budget.
pub fn build_and_size(repo: &Repo) -> Result<()> {
    let elf = build(repo)?;
    check_budgets(&measure(&elf)?)?;
    Ok(())
}

/// `board clippy`: clippy on the image's own workspace (the thumbv7em target, build-std as
/// for the build), every warning an error.
pub fn clippy(repo: &Repo) -> Result<()> {
    let toolchain = ThumbToolchain::detect()?;
    let target_dir = repo.board_target_dir()?;
    let sh = repo.shell()?;
    sh.change_dir(repo.board_dir());
    toolchain
        .cargo(&sh, &["clippy", "--release", "--target-dir"])
        .arg(&target_dir)
        .args(["--", "-D", "warnings"])
        .run()?;
    Ok(())
}

/// `board check` (the CI stage) / `board bless`: clippy, build, budgets, expected figures.
pub fn check(repo: &Repo, bless: bool) -> Result<()> {
    clippy(repo)?;
    let elf = build(repo)?;
    refuse_checkout_paths(repo, &elf)?;
    let figures = measure(&elf)?;
    check_budgets(&figures)?;
    expected::check_in(
        repo,
        "board",
        "sizes.txt",
        "arm-none-eabi-size bytes of the board image; stack-reserve is memory.x's budget, not \
         a measurement",
        &figures.lines(),
        bless,
        "cargo xtask board bless",
    )
}

fn measure(elf: &Path) -> Result<Figures> {
    let sh = Shell::new()?;
    let Sizes { text, data, bss } = Sizes::of(elf)?;
    let symbols = parse_symbols(&cmd!(sh, "arm-none-eabi-nm {elf}").read()?);
    let symbol = |name: &str| {
        symbols
            .get(name)
            .copied()
            .with_context(|| format!("no symbol {name} in {}", elf.display()))
    };
    let figures = Figures {
        text,
        data,
        bss,
        stack_reserve: symbol("_stack_reserve")?,
        stack_free: symbol("_stack_start")?.saturating_sub(symbol("_stack_end")?),
        params_start: symbol("__params_start")?,
        params_end: symbol("__params_end")?,
    };
    let sections = cmd!(sh, "arm-none-eabi-size -A -x {elf}").read()?;
    if let Some(section) = section_in(&sections, figures.params_start, figures.params_end)? {
        bail!("section {section} lies in the parameter pages");
    }
    Ok(figures)
}

fn check_budgets(figures: &Figures) -> Result<()> {
    println!(
        "board: text {} B, data {} B, bss {} B -> flash {} B (budget {FLASH_BUDGET_BYTES} B); \
         RAM {} B = data + bss + stack reserve {} B (budget {RAM_BUDGET_BYTES} B); {} B of \
         stack left free; parameter pages {:#010x}..{:#010x} hold no section",
        figures.text,
        figures.data,
        figures.bss,
        figures.flash(),
        figures.ram(),
        figures.stack_reserve,
        figures.stack_free,
        figures.params_start,
        figures.params_end
    );
    if figures.stack_free < figures.stack_reserve {
        bail!("the statics leave less stack than the reserve");
    }
    if figures.flash() > FLASH_BUDGET_BYTES || figures.ram() > RAM_BUDGET_BYTES {
        bail!("the board image is over its size budget");
    }
    Ok(())
}

/// `name -> value` of `nm`'s `value type name` lines.
fn parse_symbols(output: &str) -> BTreeMap<String, u64> {
    output
        .lines()
        .filter_map(|line| {
            let mut words = line.split_whitespace();
            let value = u64::from_str_radix(words.next()?, 16).ok()?;
            let _kind = words.next()?;
            Some((words.next()?.to_owned(), value))
        })
        .collect()
}

/// The first allocated section (`size -A -x`: name, size, address) overlapping
/// [`start`, `end`).
fn section_in(output: &str, start: u64, end: u64) -> Result<Option<String>> {
    for line in output.lines().skip(2) {
        let words: Vec<&str> = line.split_whitespace().collect();
        let [name, size, address] = words[..] else {
            continue;
        };
        let parse = |hex: &str| u64::from_str_radix(hex.trim_start_matches("0x"), 16);
        let (Ok(size), Ok(address)) = (parse(size), parse(address)) else {
            continue;
        };
        // Debug sections have address 0: not in flash.
        if size > 0 && address != 0 && address < end && address + size > start {
            return Ok(Some(name.to_owned()));
        }
    }
    Ok(None)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_path_inside_an_image_is_found_and_an_absent_one_is_not() {
        let image = b"\x00\x01/work/main/firmware/params-store/src/lib.rs\x00";
        assert!(contains(image, b"/work/main"));
        assert!(!contains(image, b"/home/ci/auv"));
        assert!(!contains(image, b""));
    }

    #[test]
    fn symbols_are_read_from_nm() {
        let nm = "00004000 A _stack_reserve\n20008000 A _stack_start\n0807c000 A __params_start\n         U undefined\n";
        let symbols = parse_symbols(nm);
        assert_eq!(symbols.get("_stack_reserve"), Some(&0x4000));
        assert_eq!(symbols.get("__params_start"), Some(&0x0807_c000));
        assert_eq!(symbols.len(), 3);
    }

    #[test]
    fn a_section_in_the_parameter_pages_is_found() {
        let sections = "board  :\nsection   size   addr\n.vector_table  0x1d8  0x8000000\n.text  0x9000  0x80001d8\n.debug_info  0x50000  0x0\n";
        assert_eq!(
            section_in(sections, 0x0807_c000, 0x0808_0000).unwrap(),
            None
        );
        let bad = format!("{sections}.params_data  0x10  0x807c010\n");
        assert_eq!(
            section_in(&bad, 0x0807_c000, 0x0808_0000)
                .unwrap()
                .as_deref(),
            Some(".params_data")
        );
    }

    #[test]
    fn ram_counts_the_stack_reserve_and_flash_the_initialised_data() {
        let figures = Figures {
            text: 1000,
            data: 10,
            bss: 200,
            stack_reserve: 4096,
            stack_free: 5000,
            params_start: 0,
            params_end: 0,
        };
        assert_eq!((figures.flash(), figures.ram()), (1010, 4306));
        assert!(check_budgets(&figures).is_ok());
        assert!(
            check_budgets(&Figures {
                stack_free: 4000,
                ..figures
            })
            .is_err()
        );
        assert!(
            check_budgets(&Figures {
                text: 200_000,
                ..figures
            })
            .is_err()
        );
        assert!(
            check_budgets(&Figures {
                bss: 30_000,
                ..figures
            })
            .is_err()
        );
    }
}
