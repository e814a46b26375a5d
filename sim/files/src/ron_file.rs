//! Reading RON files (robots, scenes) with errors that name the file, the
//! line and column, and what was expected.

use std::path::{Path, PathBuf};

/// A RON file that could not be used.
#[derive(Debug, thiserror::Error)]
pub enum RonError {
    /// The file could not be read.
    #[error("{}: {cause}", file.display())]
    Io {
        /// The file.
        file: PathBuf,
        /// Why (shown in the message, not chained: said once).
        cause: std::io::Error,
    },
    /// The text is not the expected RON.
    #[error("{}:{line}:{column}: {message}", file.display())]
    Syntax {
        /// The file.
        file: PathBuf,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What RON expected there.
        message: String,
    },
    /// A field has a value outside what it may take.
    #[error("{}:{line}: field `{field}`: expected {expected}", file.display())]
    Field {
        /// The file.
        file: PathBuf,
        /// 1-based line of the field's first mention (1 if absent).
        line: usize,
        /// The field.
        field: &'static str,
        /// What it should be.
        expected: String,
    },
}

impl RonError {
    /// An error on `field` of the RON `text` read from `path`.
    pub fn field(path: &Path, text: &str, field: &'static str, expected: String) -> RonError {
        let line = line_of(text, field).unwrap_or(1);
        RonError::Field {
            file: path.to_path_buf(),
            line,
            field,
            expected,
        }
    }
}

/// The 1-based line where `key` first appears as a word followed by a
/// colon, outside comments (a field's name, or a map key written with its
/// quotes).
pub fn line_of(text: &str, key: &str) -> Option<usize> {
    let names = |l: &str| {
        let code = l.split("//").next().unwrap_or("");
        code.match_indices(key).any(|(i, _)| {
            let before = code[..i].chars().next_back();
            !before.is_some_and(|c| c.is_alphanumeric() || c == '_')
                && code[i + key.len()..].trim_start().starts_with(':')
        })
    };
    text.lines().position(names).map(|i| i + 1)
}

/// The text of a file.
pub fn read_text(path: &Path) -> Result<String, RonError> {
    std::fs::read_to_string(path).map_err(|cause| RonError::Io {
        file: path.to_path_buf(),
        cause,
    })
}

/// Parses RON text into `T`; `path` names it in errors. An optional
/// field may be written bare (`fast_turn_straight_mm: 25.0`) or as
/// `Some(…)`.
pub fn parse<T: serde::de::DeserializeOwned>(path: &Path, text: &str) -> Result<T, RonError> {
    ron::Options::default()
        .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
        .from_str(text)
        .map_err(|e| RonError::Syntax {
            file: path.to_path_buf(),
            line: e.span.start.line,
            column: e.span.start.col,
            message: e.code.to_string(),
        })
}
