//! Configuration errors: every one names the file, the key and what is allowed.

use std::path::{Path, PathBuf};
use thiserror::Error;

#[derive(Debug, Error)]
pub enum ConfigError {
    /// The file could not be read.
    #[error("{file}: cannot read: {source}")]
    Io {
        file: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// TOML syntax error, unknown key or wrong type (reported by serde).
    #[error("{file}: key `{key}` (line {line}): {message}")]
    Parse { file: PathBuf, key: String, line: usize, message: String },
    /// A value outside its allowed range or set.
    #[error("{file}: key `{key}` = {value}: allowed: {allowed}")]
    Invalid { file: PathBuf, key: String, value: String, allowed: String },
    /// A required key is absent (after merging a run with its profile table).
    #[error("{file}: key `{key}` is missing: {allowed}")]
    Missing { file: PathBuf, key: String, allowed: String },
}

impl ConfigError {
    pub fn invalid(file: &Path, key: impl Into<String>, value: impl std::fmt::Display, allowed: impl Into<String>) -> Self {
        ConfigError::Invalid { file: file.to_path_buf(), key: key.into(), value: value.to_string(), allowed: allowed.into() }
    }

    pub fn missing(file: &Path, key: impl Into<String>, allowed: impl Into<String>) -> Self {
        ConfigError::Missing { file: file.to_path_buf(), key: key.into(), allowed: allowed.into() }
    }

    /// The key the error is about (dotted TOML path).
    pub fn key(&self) -> Option<&str> {
        match self {
            ConfigError::Io { .. } => None,
            ConfigError::Parse { key, .. } | ConfigError::Invalid { key, .. } | ConfigError::Missing { key, .. } => Some(key),
        }
    }

    /// The file the error is about.
    pub fn file(&self) -> &Path {
        match self {
            ConfigError::Io { file, .. }
            | ConfigError::Parse { file, .. }
            | ConfigError::Invalid { file, .. }
            | ConfigError::Missing { file, .. } => file,
        }
    }
}

/// The largest config file read (the real ones are a few kB).
pub const MAX_CONFIG_BYTES: u64 = 1 << 20;

/// A config file's text: only a regular file (a FIFO would block forever, `/dev/zero` never
/// ends) of at most [`MAX_CONFIG_BYTES`].
pub fn read_config_text(file: &Path) -> std::io::Result<String> {
    use std::io::Read;
    let meta = std::fs::metadata(file)?;
    if !meta.is_file() {
        return Err(std::io::Error::new(std::io::ErrorKind::InvalidInput, "not a regular file (a config is a TOML file)"));
    }
    let too_big = |n: u64| {
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("{n} bytes or more: a config holds at most {MAX_CONFIG_BYTES} bytes"),
        )
    };
    if meta.len() > MAX_CONFIG_BYTES {
        return Err(too_big(meta.len()));
    }
    let mut text = String::new();
    std::fs::File::open(file)?.take(MAX_CONFIG_BYTES + 1).read_to_string(&mut text)?;
    if text.len() as u64 > MAX_CONFIG_BYTES {
        return Err(too_big(text.len() as u64));
    }
    Ok(text)
}

/// Reads and deserializes a TOML file, turning serde's error into one that
/// names the dotted key (recovered from the error's span: the `[table]`
/// header in force and the `key =` on the offending line).
pub fn parse_toml<T: serde::de::DeserializeOwned>(file: &Path) -> Result<T, ConfigError> {
    let text = read_config_text(file).map_err(|source| ConfigError::Io { file: file.to_path_buf(), source })?;
    parse_toml_str(file, &text)
}

/// As [`parse_toml`], from text already read (`file` only labels errors).
pub fn parse_toml_str<T: serde::de::DeserializeOwned>(file: &Path, text: &str) -> Result<T, ConfigError> {
    toml::from_str(text).map_err(|e| {
        let (key, line) = match e.span() {
            Some(span) => key_at(text, span.start),
            None => (String::from("<document>"), 0),
        };
        ConfigError::Parse { file: file.to_path_buf(), key, line, message: explain(e.message().trim()) }
    })
}

/// serde's message for a failed untagged enum says nothing useful; say what
/// is allowed instead.
fn explain(message: &str) -> String {
    if message.contains("untagged enum GridSpec") {
        "expected a non-empty list of numbers, e.g. [0.5, 0.8], or an inclusive range \
         { from = 0.5, to = 1.0, steps = 51 } with exactly the keys from, to, steps"
            .to_string()
    } else {
        message.to_string()
    }
}

/// The dotted key path and 1-based line at byte `offset` of a TOML text.
///
/// Good enough for error messages: it understands `[a.b]`, `[[a]]` headers
/// and `k = v` / `a.b = v` lines, which is all our configs use.
pub fn key_at(text: &str, offset: usize) -> (String, usize) {
    let offset = offset.min(text.len());
    let before = &text[..offset];
    let line_no = before.matches('\n').count();
    let lines: Vec<&str> = text.lines().collect();
    let line = lines.get(line_no).copied().unwrap_or("");
    let mut table = String::new();
    for l in lines.iter().take(line_no + 1).rev() {
        let t = l.trim();
        if t.starts_with('[') {
            table = t.trim_start_matches('[').trim_end_matches(']').trim().to_string();
            // A header line is itself the offending line: report the table.
            break;
        }
    }
    let trimmed = line.trim();
    let key = if !trimmed.starts_with('[') && trimmed.contains('=') {
        let k = trimmed.split('=').next().unwrap_or("").trim().trim_matches('"');
        if table.is_empty() { k.to_string() } else { format!("{table}.{k}") }
    } else if table.is_empty() {
        String::from("<document>")
    } else {
        table
    };
    (key, line_no + 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn key_at_finds_table_and_key() {
        let text = "a = 1\n[runs.scan]\nn_particles = \"x\"\n[runs.scan.quick]\nalpha = [1]\n";
        let off = text.find("\"x\"").unwrap();
        assert_eq!(key_at(text, off), ("runs.scan.n_particles".to_string(), 3));
        let off = text.find("[1]").unwrap();
        assert_eq!(key_at(text, off), ("runs.scan.quick.alpha".to_string(), 5));
        assert_eq!(key_at(text, 2), ("a".to_string(), 1));
    }
}
