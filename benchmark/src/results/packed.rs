//! Committed run records keep their long phase log packed: `train.jsonl.xz` (xz -9e, the
//! smallest) or `train.jsonl.gz` (gzip -9n, older records). Reading a record file falls back to
//! its packed copy when the plain file is absent, so `report`, `submit` and the site read
//! committed folders as they are.

use std::fs::File;
use std::io::{BufRead, BufReader, Read};
use std::path::{Path, PathBuf};

use super::error::{io_err, ResultsError};

/// The ways a record file may be packed, in the order they are looked for.
const PACKINGS: [&str; 2] = ["xz", "gz"];

/// `path` with `.ext` appended (`train.jsonl` -> `train.jsonl.xz`).
fn with_extension_added(path: &Path, ext: &str) -> PathBuf {
    let mut name = path.as_os_str().to_owned();
    name.push(".");
    name.push(ext);
    PathBuf::from(name)
}

/// The packed copy read in place of `path` when `path` itself is absent: `<path>.xz`, else
/// `<path>.gz`; `None` when the file exists or neither copy does.
pub fn packed_copy(path: &Path) -> Option<PathBuf> {
    if path.exists() {
        return None;
    }
    PACKINGS.iter().map(|ext| with_extension_added(path, ext)).find(|p| p.exists())
}

/// A buffered reader over a record file, or over its packed copy, unpacked ([`packed_copy`]).
pub fn open_record(path: &Path) -> Result<Box<dyn BufRead>, ResultsError> {
    let Some(packed) = packed_copy(path) else {
        return Ok(Box::new(BufReader::new(File::open(path).map_err(io_err("open", path))?)));
    };
    let file = BufReader::new(File::open(&packed).map_err(io_err("open", &packed))?);
    let unpacked: Box<dyn Read> = match packed.extension().and_then(|e| e.to_str()) {
        Some("xz") => Box::new(lzma_rust2::XzReader::new(file, true)),
        _ => Box::new(flate2::bufread::GzDecoder::new(file)),
    };
    Ok(Box::new(BufReader::new(unpacked)))
}

/// The bytes of a record file, or of its packed copy, unpacked: how committed records are read
/// as text (the site's raw copies, fuzz seeds).
pub fn read_record_bytes(path: &Path) -> Result<Vec<u8>, ResultsError> {
    let mut out = Vec::new();
    let shown = packed_copy(path).unwrap_or_else(|| path.to_path_buf());
    open_record(path)?.read_to_end(&mut out).map_err(io_err("read", &shown))?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use std::fs;
    use std::io::Write as _;

    use super::*;
    use crate::results::read_jsonl;

    /// `printf '{"a":1}\n{"a":2}\n' | xz -9e`.
    const XZ_TWO_ROWS: [u8; 72] = [
        0xfd, 0x37, 0x7a, 0x58, 0x5a, 0x00, 0x00, 0x04, 0xe6, 0xd6, 0xb4, 0x46, 0x02, 0x00, 0x21,
        0x01, 0x1c, 0x00, 0x00, 0x00, 0x10, 0xcf, 0x58, 0xcc, 0x01, 0x00, 0x0f, 0x7b, 0x22, 0x61,
        0x22, 0x3a, 0x31, 0x7d, 0x0a, 0x7b, 0x22, 0x61, 0x22, 0x3a, 0x32, 0x7d, 0x0a, 0x00, 0x14,
        0x5f, 0x11, 0x02, 0x79, 0xf7, 0x0d, 0xcc, 0x00, 0x01, 0x28, 0x10, 0xe5, 0x0b, 0x6c, 0x60,
        0x1f, 0xb6, 0xf3, 0x7d, 0x01, 0x00, 0x00, 0x00, 0x00, 0x04, 0x59, 0x5a,
    ];

    fn rows(path: &Path) -> Vec<serde_json::Value> {
        read_jsonl(path).unwrap()
    }

    #[test]
    fn a_packed_log_is_read_when_the_plain_one_is_absent_and_xz_wins_over_gzip() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("train.jsonl");
        let mut gz = flate2::write::GzEncoder::new(
            File::create(with_extension_added(&path, "gz")).unwrap(),
            flate2::Compression::best(),
        );
        gz.write_all(b"{\"a\":9}\n").unwrap();
        gz.finish().unwrap();
        assert_eq!(rows(&path), vec![serde_json::json!({"a": 9})]);
        fs::write(with_extension_added(&path, "xz"), XZ_TWO_ROWS).unwrap();
        assert_eq!(rows(&path), vec![serde_json::json!({"a": 1}), serde_json::json!({"a": 2})]);
        assert_eq!(read_record_bytes(&path).unwrap(), b"{\"a\":1}\n{\"a\":2}\n");
        // The plain file wins when it exists.
        fs::write(&path, "{\"a\":3}\n").unwrap();
        assert_eq!(rows(&path), vec![serde_json::json!({"a": 3})]);
    }

    #[test]
    fn a_damaged_xz_copy_is_an_error_naming_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("train.jsonl");
        let mut bad = XZ_TWO_ROWS;
        bad[30] ^= 0xff;
        fs::write(with_extension_added(&path, "xz"), bad).unwrap();
        let err = read_record_bytes(&path).unwrap_err().to_string();
        assert!(err.contains("train.jsonl.xz"), "{err}");
    }
}
