//! Where a finished recording goes: from its temporary file onto the path the user gave, but
//! never over a file that is not a recording spp-bench wrote (one may appear there during a
//! long run): then the recording stays in its temporary file and the error names both.

use std::io::Read;
use std::path::Path;

use super::RecordError;

/// The first bytes of an MCAP file.
pub const MCAP_MAGIC: &[u8] = b"\x89MCAP";
/// The first bytes of a rerun `.rrd` file.
pub const RRD_MAGIC: &[u8] = b"RR";

/// Whether a file starting with `head` is a recording spp-bench wrote: the format's magic, and
/// "spp-bench" (the MCAP profile, the rerun application id) in its first bytes.
pub fn is_spp_recording(head: &[u8], magic: &[u8]) -> bool {
    head.starts_with(magic) && head.windows(b"spp-bench".len()).any(|w| w == b"spp-bench")
}

/// The first 4 KiB of `path` (empty when it cannot be read).
fn head(path: &Path) -> Vec<u8> {
    let mut out = Vec::new();
    if let Ok(f) = std::fs::File::open(path) {
        let _ = f.take(4096).read_to_end(&mut out);
    }
    out
}

/// Renames `tmp` onto `path`; refuses when `path` is now a folder or a file that is not a
/// recording spp-bench wrote (`Err`, and `tmp` is left in place, named in the message).
pub fn publish(tmp: &Path, path: &Path, magic: &[u8]) -> Result<(), RecordError> {
    let taken = path.is_dir() || (path.exists() && !is_spp_recording(&head(path), magic));
    if taken {
        return Err(RecordError(format!(
            "{} was created by something else during the run; nothing was replaced: the \
             recording is kept at {}",
            path.display(),
            tmp.display()
        )));
    }
    std::fs::rename(tmp, path)
        .map_err(|e| RecordError(format!("cannot write {}: {e}", path.display())))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_that_appeared_during_the_run_is_not_replaced_and_the_recording_is_kept() {
        let dir = tempfile::tempdir().unwrap();
        let (tmp, path) = (dir.path().join(".ep.mcap.tmp-1"), dir.path().join("ep.mcap"));
        std::fs::write(&tmp, b"\x89MCAP0\r\n spp-bench recording").unwrap();
        std::fs::write(&path, "the user's").unwrap();
        let e = publish(&tmp, &path, MCAP_MAGIC).unwrap_err().to_string();
        assert!(e.contains("ep.mcap") && e.contains(".ep.mcap.tmp-1"), "{e}");
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "the user's");
        assert!(tmp.exists());
        std::fs::remove_file(&path).unwrap();
        publish(&tmp, &path, MCAP_MAGIC).unwrap();
        assert!(is_spp_recording(&std::fs::read(&path).unwrap(), MCAP_MAGIC) && !tmp.exists());
        // an earlier recording of ours is replaced
        std::fs::write(&tmp, b"\x89MCAP0\r\n spp-bench newer").unwrap();
        publish(&tmp, &path, MCAP_MAGIC).unwrap();
        assert!(std::fs::read(&path).unwrap().ends_with(b"newer"));
    }
}
