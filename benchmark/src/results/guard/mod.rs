//! What a command may write over: the checks every writer of a user-given path makes first, so
//! that nothing it did not write is deleted or replaced.
//!
//! - A folder a command fills or replaces (`site`, `report`) must be missing, empty, or one the
//!   same command wrote before: it leaves a marker file [`MARKER`] naming itself and every
//!   top-level entry it wrote; a folder holding anything else (an entry the marker does not
//!   list, or no marker) is refused, naming the folder and what is in it. A folder an older
//!   version wrote, before markers, is recognised by its layout ([`legacy_layout`]).
//! - A regular file is never replaced by a folder; a file a command writes (`leaderboard
//!   --out`, recordings) is replaced only when it is one the command wrote (its caller decides
//!   by the file's contents), or never.
//! - `.`, `..`, `/`, the home folder and every ancestor of the current folder are refused as
//!   folders to replace: replacing one would take the caller's own files with it.

mod check;
mod marker;
mod protected;
mod replace;

pub use check::{check_file, check_folder, FolderState, GuardError, Listing};
pub use marker::{legacy_layout, marker, write_marker, Marker, MARKER};
pub use protected::check_not_protected;
pub use replace::{replace_folder, ReplaceError};

#[cfg(test)]
mod tests;
