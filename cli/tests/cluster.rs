//! The batch-scheduler recipes of `docs/research.md` run here as a
//! scheduler would run them: `docs/cluster/sweep.sbatch` once per Slurm
//! array task, and the shell command of `docs/cluster/sweep-job.yaml` once
//! per Kubernetes completion index, each a process of its own with the
//! environment the scheduler sets. Their shards, concatenated in the order
//! the recipes' `cat` gives, must be the unsharded sweep byte for byte.

#[allow(dead_code)]
mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::{entries, scratch_dir, stderr, stdout};

/// The grid both recipes sweep (checked to be in each of them).
const GRID: [&str; 4] = ["--x", "k=5:100:64", "--y", "bt=0.5:10:64"];

fn recipe(name: &str) -> (PathBuf, String) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../docs/cluster")
        .join(name);
    let text = std::fs::read_to_string(&path).expect("read the recipe");
    assert!(text.contains(&GRID.join(" ")), "{name} sweeps another grid");
    (path, text)
}

/// The unsharded sweep, as one process on two threads.
fn whole_sweep() -> String {
    let output = common::forcetrack(&[&["sweep"][..], &GRID, &["--threads", "2"]].concat());
    assert!(output.status.success(), "{}", stderr(&output));
    stdout(&output)
}

/// `cat dir/shard-*.csv`: the shards in the shell's sorted order.
fn concatenated(dir: &Path) -> String {
    let names = entries(dir);
    assert!(
        names
            .iter()
            .all(|n| n.starts_with("shard-") && n.ends_with(".csv")),
        "{names:?}"
    );
    names
        .iter()
        .map(|name| std::fs::read_to_string(dir.join(name)).expect("read a shard"))
        .collect()
}

/// The number after `key` on the line that holds it.
fn number_after(text: &str, key: &str) -> usize {
    let line = text
        .lines()
        .find(|l| l.contains(key))
        .unwrap_or_else(|| panic!("no `{key}`"));
    let rest = &line[line.find(key).unwrap() + key.len()..];
    let digits: String = rest
        .chars()
        .skip_while(|c| !c.is_ascii_digit())
        .take_while(char::is_ascii_digit)
        .collect();
    digits
        .parse()
        .unwrap_or_else(|_| panic!("no number after `{key}` in `{line}`"))
}

#[test]
fn the_slurm_array_script_s_shards_concatenate_to_the_whole_sweep() {
    let (script, text) = recipe("sweep.sbatch");
    let tasks = number_after(&text, "#SBATCH --array=1-");
    assert!(tasks >= 2, "{tasks} array tasks");
    let dir = scratch_dir("slurm-shards");
    let shards = dir.join("shards");
    for task in 1..=tasks {
        let output = Command::new("bash")
            .arg(&script)
            .current_dir(&*dir)
            .env("FORCETRACK", env!("CARGO_BIN_EXE_forcetrack"))
            .env("SLURM_ARRAY_TASK_ID", task.to_string())
            .env("SLURM_ARRAY_TASK_COUNT", tasks.to_string())
            .env("SLURM_CPUS_PER_TASK", "2")
            .output()
            .expect("run bash");
        assert!(output.status.success(), "task {task}: {}", stderr(&output));
    }
    assert_eq!(entries(&shards).len(), tasks);
    assert_eq!(concatenated(&shards), whole_sweep());
}

/// The folded (`>-`) scalar after `args:` in the manifest: its lines
/// joined by spaces, as YAML folds them.
fn folded_args(manifest: &str) -> String {
    let mut lines = manifest.lines().skip_while(|l| l.trim() != "- >-");
    let marker = lines.next().expect("the manifest's `args: - >-` block");
    let indent = marker.len() - marker.trim_start().len();
    lines
        .take_while(|l| l.len() - l.trim_start().len() > indent && !l.trim().is_empty())
        .map(str::trim)
        .collect::<Vec<_>>()
        .join(" ")
}

#[test]
fn the_kubernetes_indexed_job_s_shards_concatenate_to_the_whole_sweep() {
    let (_, manifest) = recipe("sweep-job.yaml");
    assert!(manifest.contains("completionMode: Indexed"));
    let completions = number_after(&manifest, "completions:");
    let shards_env = number_after(&manifest, "value: \"");
    assert_eq!(shards_env, completions, "SHARDS must equal completions");
    assert!(manifest.contains("command: [\"/bin/sh\", \"-c\"]"));
    let command = folded_args(&manifest);
    assert!(command.contains("forcetrack sweep"), "{command}");

    let dir = scratch_dir("k8s-shards");
    let bin_dir = Path::new(env!("CARGO_BIN_EXE_forcetrack"))
        .parent()
        .unwrap();
    let path = format!(
        "{}:{}",
        bin_dir.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    for index in 0..completions {
        let output = Command::new("/bin/sh")
            .args(["-c", &command])
            .env("PATH", &path)
            .env("JOB_COMPLETION_INDEX", index.to_string())
            .env("SHARDS", completions.to_string())
            .env("RESULTS", &*dir)
            .output()
            .expect("run /bin/sh");
        assert!(
            output.status.success(),
            "index {index}: {}",
            stderr(&output)
        );
    }
    assert_eq!(entries(&dir).len(), completions);
    assert_eq!(concatenated(&dir), whole_sweep());
}
