//! The benchmarks' tables in `docs/benchmarks.md`: each `cargo xtask
//! bench-*` task ends by rewriting its own table there (between two
//! comment lines that name it), so the page holds the latest figures and
//! git holds the earlier ones.

use std::fs;

use crate::{repo_root, TaskResult};

const BENCHMARKS_DOC: &str = "docs/benchmarks.md";

/// One row: the figure, its target ("" for none), what was measured.
pub type Row = (String, String, String);

fn begin_marker(task: &str) -> String {
    format!("<!-- table of cargo xtask {task}: rewritten by it -->")
}

fn end_marker(task: &str) -> String {
    format!("<!-- end of the table of cargo xtask {task} -->")
}

/// Replaces `task`'s table in `docs/benchmarks.md` by `rows`, with a line
/// naming the commit and machine they were measured on.
pub fn write_table(task: &str, rows: &[Row]) -> TaskResult {
    let path = repo_root().join(BENCHMARKS_DOC);
    let text = fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let table = table(rows, &provenance());
    let updated = replace_between(&text, &begin_marker(task), &end_marker(task), &table)
        .ok_or_else(|| {
            format!(
                "{BENCHMARKS_DOC} has no `{}` … `{}` pair for this table",
                begin_marker(task),
                end_marker(task)
            )
        })?;
    fs::write(&path, updated).map_err(|e| format!("{}: {e}", path.display()))?;
    println!("\n    {BENCHMARKS_DOC}: the table of `cargo xtask {task}` rewritten");
    Ok(())
}

fn table(rows: &[Row], provenance: &str) -> String {
    let mut out = format!("{provenance}\n\n| figure | target | measured |\n|---|---|---|\n");
    for (figure, target, measured) in rows {
        out.push_str(&format!("| {figure} | {target} | {measured} |\n"));
    }
    out
}

/// `text` with what lies between the lines `begin` and `end` replaced by
/// `body`; `None` unless both occur, in that order.
fn replace_between(text: &str, begin: &str, end: &str, body: &str) -> Option<String> {
    let start = text.find(begin)? + begin.len();
    let stop = start + text[start..].find(end)?;
    Some(format!("{}\n{body}{}", &text[..start], &text[stop..]))
}

/// "Measured at commit abc1234 on <CPU>, N cores." (what can be found).
fn provenance() -> String {
    let commit = std::process::Command::new("git")
        .args(["rev-parse", "--short", "HEAD"])
        .current_dir(repo_root())
        .output()
        .ok()
        .and_then(|out| String::from_utf8(out.stdout).ok())
        .map(|s| s.trim().to_owned())
        .filter(|s| !s.is_empty())
        .unwrap_or_else(|| "unknown".into());
    let cpu = fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|info| {
            info.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split_once(':'))
                .map(|(_, name)| name.trim().to_owned())
        })
        .unwrap_or_else(|| "an unknown CPU".into());
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    format!("Measured at commit {commit} on {cpu}, {cores} cores (the release build).")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_page_has_a_table_for_each_bench_task() {
        let text = fs::read_to_string(repo_root().join(BENCHMARKS_DOC)).unwrap();
        for task in [
            "bench-core",
            "bench-page",
            "bench-page, its gain map",
            "bench-sweep",
        ] {
            assert!(
                replace_between(&text, &begin_marker(task), &end_marker(task), "").is_some(),
                "{BENCHMARKS_DOC} has no table for {task}"
            );
        }
    }

    #[test]
    fn only_the_named_table_is_replaced() {
        let (b, e) = (begin_marker("bench-x"), end_marker("bench-x"));
        let text = format!("intro\n{b}\nold table\n{e}\nafter\n");
        let rows = [("ratio".to_owned(), "≥ 2×".to_owned(), "3×".to_owned())];
        let body = table(&rows, "Measured here.");
        let new = replace_between(&text, &b, &e, &body).unwrap();
        assert_eq!(
            new,
            format!("intro\n{b}\nMeasured here.\n\n| figure | target | measured |\n|---|---|---|\n| ratio | ≥ 2× | 3× |\n{e}\nafter\n")
        );
        // Rewriting again gives the same text.
        assert_eq!(replace_between(&new, &b, &e, &body).unwrap(), new);
        assert!(replace_between("no markers", &b, &e, &body).is_none());
        assert!(replace_between(&format!("{e}\n{b}\n"), &b, &e, &body).is_none());
    }
}
