//! Output files: a run's directory, written atomically (temp file + rename)
//! so an interrupted or failed run never leaves a half-written file where a
//! good one was.

use serde::Serialize;
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Why an output could not be written.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// The directory could not be created.
    #[error("cannot create output directory {path}: {source}")]
    CreateDir {
        /// The directory.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// A file could not be written.
    #[error("cannot write {path}: {source}")]
    Write {
        /// The file.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// A CSV row could not be encoded.
    #[error("cannot encode CSV for {path}: {source}")]
    Csv {
        /// The file.
        path: PathBuf,
        /// The encoder error.
        source: csv::Error,
    },
    /// A plot could not be drawn.
    #[error("cannot draw plot {path}: {message}")]
    Plot {
        /// The file.
        path: PathBuf,
        /// What the plotting backend said.
        message: String,
    },
}

/// A directory that receives a run's outputs.
#[derive(Debug, Clone)]
pub struct OutputDir {
    root: PathBuf,
}

impl OutputDir {
    /// Create (if needed) the directory `root`.
    pub fn create(root: impl AsRef<Path>) -> Result<Self, OutputError> {
        let root = root.as_ref().to_path_buf();
        fs::create_dir_all(&root).map_err(|source| OutputError::CreateDir { path: root.clone(), source })?;
        Ok(Self { root })
    }

    /// The path of `name` inside the directory.
    pub fn path(&self, name: &str) -> PathBuf {
        self.root.join(name)
    }

    /// Write `bytes` to `name` atomically.
    pub fn write_bytes(&self, name: &str, bytes: &[u8]) -> Result<PathBuf, OutputError> {
        let path = self.path(name);
        let tmp = self.path(&format!(".{name}.tmp"));
        let err = |source| OutputError::Write { path: path.clone(), source };
        let mut f = fs::File::create(&tmp).map_err(err)?;
        f.write_all(bytes).map_err(err)?;
        f.sync_all().map_err(err)?;
        fs::rename(&tmp, &path).map_err(err)?;
        Ok(path)
    }

    /// Write a value as pretty JSON.
    pub fn write_json<T: Serialize>(&self, name: &str, value: &T) -> Result<PathBuf, OutputError> {
        let mut text = serde_json::to_string_pretty(value).expect("report types serialise to JSON");
        text.push('\n');
        self.write_bytes(name, text.as_bytes())
    }

    /// Write rows as CSV with a header taken from the row type's fields.
    pub fn write_csv<T: Serialize>(&self, name: &str, rows: &[T]) -> Result<PathBuf, OutputError> {
        let path = self.path(name);
        let mut w = csv::Writer::from_writer(Vec::new());
        for r in rows {
            w.serialize(r).map_err(|source| OutputError::Csv { path: path.clone(), source })?;
        }
        let bytes = w.into_inner().map_err(|e| OutputError::Csv { path: path.clone(), source: e.into_error().into() })?;
        self.write_bytes(name, &bytes)
    }
}
