//! Helpers for the end-to-end tests in `tests/`: finding the shared
//! competition mazes and reading the project's own.
#![warn(missing_docs)]

use std::path::PathBuf;

/// The repository root.
pub fn repo_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// `../shared/mazes/<set>` beside the repository, or None (with a printed
/// notice) where it is absent, so that a test can skip.
pub fn shared_mazes(set: &str) -> Option<PathBuf> {
    let dir = repo_root().join("../shared/mazes").join(set);
    if dir.is_dir() {
        Some(dir)
    } else {
        println!(
            "notice: {} is absent; skipping the shared-maze part of this test",
            dir.display()
        );
        None
    }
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
