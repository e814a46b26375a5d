//! Mazes as files and as rules: finding and reading maze files, the rules
//! of a legal classic maze ([`rules`]), and the project's own mazes from a
//! seed ([`generate`]).

pub mod generate;
pub mod rules;

use std::path::{Path, PathBuf};

use rayon::prelude::*;

use crate::mazefile::{self, MazeFile, ReadError};

/// Maze files under the given paths (folders are read recursively, files
/// with a known maze extension only), in a stable order.
pub fn maze_paths(paths: &[PathBuf]) -> std::io::Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    for p in paths {
        if p.is_dir() {
            let mut entries: Vec<PathBuf> = std::fs::read_dir(p)?
                .map(|e| e.map(|e| e.path()))
                .collect::<Result<_, _>>()?;
            entries.sort();
            for e in entries {
                if e.is_dir() {
                    out.extend(maze_paths(&[e])?);
                } else if mazefile::Format::from_path(&e).is_some() {
                    out.push(e);
                }
            }
        } else {
            out.push(p.clone());
        }
    }
    Ok(out)
}

/// Reads the mazes; a file that fails is returned as its error.
pub fn read_all(paths: &[PathBuf]) -> Vec<Result<MazeFile, ReadError>> {
    paths
        .par_iter()
        .map(|p| mazefile::read(Path::new(p)))
        .collect()
}
