//! What the command-line tests share: running `mousetwin`, and finding
//! the shared competition mazes beside the repository.

use std::path::PathBuf;
use std::process::{Command, Output};

/// A fresh directory for one test's files, `mousetwin-<test set>-<name>-…`
/// in the system's temporary directory, removed when dropped.
pub fn temp(set: &str, name: &str) -> tempfile::TempDir {
    tempfile::Builder::new()
        .prefix(&format!("mousetwin-{set}-{name}-"))
        .tempdir()
        .expect("a temporary directory")
}

/// Runs `mousetwin` with `args`.
pub fn mousetwin(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_mousetwin"))
        .args(args)
        .output()
        .expect("runs")
}

/// A run's standard output.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// A run's standard error.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// `../shared/mazes/<set>`: a failure under CI (which has it), elsewhere
/// None with a notice past the test harness's capture.
pub fn shared(set: &str) -> Option<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../shared/mazes")
        .join(set);
    if dir.is_dir() {
        return Some(dir);
    }
    assert!(
        std::env::var_os("CI").is_none(),
        "{} is absent, and CI has it",
        dir.display()
    );
    use std::io::Write;
    let _ = writeln!(
        std::io::stderr(),
        "notice: {} is absent; skipping",
        dir.display()
    );
    None
}
