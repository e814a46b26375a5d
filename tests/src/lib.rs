//! Helpers for the end-to-end tests in `tests/`: finding the shared
//! competition mazes and reading the project's own.
#![warn(missing_docs)]

use std::io::Write;
use std::path::PathBuf;

/// The repository root.
pub fn repo_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// `../shared/mazes/<set>` beside the repository. Where it is absent: under
/// CI (the `CI` variable set, as CI has it) the test fails; elsewhere None,
/// with a notice on the terminal (written past the test harness's capture,
/// so that a skip is seen), and the test skips that part.
pub fn shared_mazes(set: &str) -> Option<PathBuf> {
    let dir = repo_root().join("../shared/mazes").join(set);
    if dir.is_dir() {
        return Some(dir);
    }
    assert!(
        std::env::var_os("CI").is_none(),
        "{} is absent, and CI has it: the test cannot run",
        dir.display()
    );
    // The harness captures print!; a write to the stderr handle is seen.
    let _ = writeln!(
        std::io::stderr(),
        "notice: {} is absent; skipping the shared-maze part of this test",
        dir.display()
    );
    None
}

/// Every maze file of `../shared/mazes/<set>`, read (each must read), or
/// None where the folder is absent.
pub fn read_shared(set: &str) -> Option<Vec<mousetwin::mazefile::MazeFile>> {
    let dir = shared_mazes(set)?;
    let paths = mousetwin::maze::maze_paths(&[dir]).expect("listing the maze folder");
    Some(
        mousetwin::maze::read_all(&paths)
            .into_iter()
            .map(|r| r.expect("a shared maze reads"))
            .collect(),
    )
}
