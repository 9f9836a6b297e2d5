//! `cargo xtask layers`: the crates stack the way the README draws them.
//!
//! Each rule names a crate and the workspace crates it must never depend on (normal
//! dependencies, direct or through others, as `cargo tree -e normal` resolves them). The
//! control core in particular knows no bus message: `auv-core` must not reach `protocol`.

use anyhow::{Result, bail};
use xshell::cmd;

use crate::repo::Repo;

/// (crate, crates it must not depend on, why).
const RULES: &[(&str, &[&str], &str)] = &[
    (
        "auv-bus",
        &["protocol", "auv-core", "auv-node"],
        "a CAN driver implements the Bus trait without any message type or control law",
    ),
    (
        "auv-core",
        &["protocol", "auv-bus", "auv-node", "auv-drivers"],
        "the control core knows no bus: the node converts at its boundary",
    ),
    (
        "protocol",
        &["auv-core", "auv-node"],
        "the messages are the bus's, not the firmware's",
    ),
    (
        "auv-frame-stream",
        &["protocol", "auv-core", "auv-node"],
        "the byte-stream transport carries CAN frames, like a CAN controller: no message type",
    ),
    (
        "auv-drivers",
        &["protocol", "auv-bus", "auv-node", "auv-linux", "host-sim"],
        "a driver knows its chip and the unit types, not the bus, the node or the host",
    ),
    (
        "auv-params-store",
        &["protocol", "auv-bus", "auv-core", "auv-node"],
        "the store keeps (key, value) pairs; what they mean and allow is the core's",
    ),
    (
        "auv-node",
        &["auv-linux", "host-sim"],
        "the node is no_std firmware: it never reaches the host crates",
    ),
    (
        "auv-board-support",
        &["auv-linux", "host-sim"],
        "the board's decisions are no_std firmware: they never reach the host crates",
    ),
];

/// Checks every rule; fails naming the first crate that breaks one.
pub fn check(repo: &Repo) -> Result<()> {
    let sh = repo.shell()?;
    for (krate, forbidden, why) in RULES {
        let tree = cmd!(sh, "cargo tree --quiet -p {krate} -e normal --prefix none").read()?;
        let reached: Vec<&str> = tree
            .lines()
            .filter_map(|line| line.split_whitespace().next())
            .filter(|name| forbidden.contains(name))
            .collect();
        if let Some(name) = reached.first() {
            bail!("{krate} depends on {name}: it must not ({why})");
        }
        println!("layers: {krate} reaches none of {}", forbidden.join(", "));
    }
    Ok(())
}
