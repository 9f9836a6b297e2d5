//! The Slurm job-array script (`campaigns/slurm/sweep.sbatch`): its shard and merge commands
//! give the one-process table, run locally with `SLURM_ARRAY_TASK_ID` set as Slurm sets it,
//! and, with `AUV_SLURM=1` (`cargo xtask ci`'s slurm stage), on a real single-node Slurm
//! cluster started from Debian's packages.

use host_sim::campaign::Campaign;
use host_sim::campaign::sweep::{self, LogLevel, Options};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

fn crate_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn small() -> PathBuf {
    crate_dir().join("tests/campaigns/small.toml")
}

fn slurm_dir() -> PathBuf {
    crate_dir().join("campaigns/slurm")
}

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("host-sim-slurm-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The table one process writes.
fn one_process_table(dir: &Path) -> String {
    let campaign = Campaign::from_file(&small()).unwrap_or_else(|e| panic!("{}", e.chain()));
    let options = Options {
        out: dir.to_path_buf(),
        log: LogLevel::None,
        jobs: Some(2),
        shard: None,
        progress: false,
        plots: false,
    };
    sweep::sweep(&campaign, &options).unwrap();
    std::fs::read_to_string(dir.join("results.csv")).unwrap()
}

fn script(out: &Path, shards: u32, task: Option<u32>) -> Command {
    let mut c = Command::new("sh");
    c.arg(slurm_dir().join("sweep.sbatch"))
        .env("CAMPAIGN", small())
        .env("OUT", out)
        .env("SHARDS", shards.to_string())
        .env("HOST_SIM", env!("CARGO_BIN_EXE_host-sim"))
        .env("LOG", "none")
        .env_remove("SLURM_ARRAY_TASK_ID");
    if let Some(t) = task {
        c.env("SLURM_ARRAY_TASK_ID", t.to_string());
    }
    c
}

fn ok(c: &mut Command) {
    let out = c.output().unwrap_or_else(|e| panic!("{c:?}: {e}"));
    assert!(
        out.status.success(),
        "{c:?}: {}\n{}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn the_sbatch_scripts_array_tasks_and_merge_give_the_one_process_table() {
    let base = temp("local");
    let expected = one_process_table(&base.join("one"));
    let out = base.join("out");
    for task in 0..3 {
        ok(&mut script(&out, 3, Some(task)));
    }
    ok(&mut script(&out, 3, None));
    let merged = std::fs::read_to_string(out.join("merged/results.csv")).unwrap();
    assert_eq!(merged, expected);
    // The merge refuses when a shard did not run.
    std::fs::remove_dir_all(out.join("shard-1")).unwrap();
    let failed = script(&out, 3, None).output().unwrap();
    assert!(!failed.status.success());
    assert!(String::from_utf8_lossy(&failed.stderr).contains("shard-1"));
    let _ = std::fs::remove_dir_all(&base);
}

/// Stops the cluster however the test ends.
struct Cluster(PathBuf);

impl Drop for Cluster {
    fn drop(&mut self) {
        let _ = Command::new("sh")
            .arg(slurm_dir().join("single-node.sh"))
            .arg("stop")
            .arg(&self.0)
            .status();
    }
}

#[test]
fn a_real_slurm_array_and_its_merge_job_give_the_one_process_table() {
    if std::env::var("AUV_SLURM").as_deref() != Ok("1") {
        eprintln!(
            "a Slurm cluster is not started here: cargo xtask ci's slurm stage runs this test \
             (AUV_SLURM=1, as root, with slurm-wlm and munge installed)"
        );
        return;
    }
    let base = temp("real");
    let expected = one_process_table(&base.join("one"));
    let state = base.join("cluster");
    let started = Instant::now();
    ok(Command::new("sh")
        .arg(slurm_dir().join("single-node.sh"))
        .arg("start")
        .arg(&state));
    let cluster = Cluster(state.clone());
    eprintln!(
        "single-node Slurm up in {:.1} s",
        started.elapsed().as_secs_f64()
    );
    let conf = state.join("slurm.conf");
    let out = base.join("out");
    let submitted = Command::new("sh")
        .arg(slurm_dir().join("submit.sh"))
        .arg(small())
        .arg(&out)
        .arg("3")
        .env("SLURM_CONF", &conf)
        .env("HOST_SIM", env!("CARGO_BIN_EXE_host-sim"))
        .env("LOG", "none")
        .output()
        .unwrap();
    assert!(
        submitted.status.success(),
        "submit.sh: {}",
        String::from_utf8_lossy(&submitted.stderr)
    );
    let merge_job = String::from_utf8_lossy(&submitted.stdout).trim().to_owned();
    assert!(!merge_job.is_empty(), "submit.sh printed no job id");
    let merged = out.join("merged/results.csv");
    let deadline = Instant::now() + Duration::from_secs(300);
    loop {
        let queue = Command::new("squeue")
            .args(["-h", "-o", "%i %T"])
            .env("SLURM_CONF", &conf)
            .output()
            .unwrap();
        let queue = String::from_utf8_lossy(&queue.stdout).into_owned();
        if queue.trim().is_empty() {
            break;
        }
        assert!(
            Instant::now() < deadline,
            "jobs still queued after 300 s:\n{queue}"
        );
        std::thread::sleep(Duration::from_millis(500));
    }
    let table = std::fs::read_to_string(&merged).unwrap_or_else(|e| {
        let logs: Vec<String> = std::fs::read_dir(&out)
            .into_iter()
            .flatten()
            .flatten()
            .filter(|e| e.file_name().to_string_lossy().ends_with(".out"))
            .map(|e| std::fs::read_to_string(e.path()).unwrap_or_default())
            .collect();
        panic!(
            "{}: {e} (job {merge_job}); job logs:\n{}",
            merged.display(),
            logs.join("\n")
        )
    });
    assert_eq!(table, expected);
    eprintln!(
        "Slurm array of 3 shards and the merge: {} rows equal to the one-process table, {:.1} s",
        table.lines().count() - 1,
        started.elapsed().as_secs_f64()
    );
    // Stopped before its directory (the daemons' pid files) goes.
    drop(cluster);
    let _ = std::fs::remove_dir_all(&base);
}
