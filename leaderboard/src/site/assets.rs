//! The site's style sheet and script, built into the binary so a site needs nothing else.

/// `assets/site.css`.
pub(crate) const CSS: &str = include_str!("../../assets/site.css");
/// `assets/site.js`: sortable tables, the leaderboard's filters, the curves' hover text and
/// legend toggles.
pub(crate) const JS: &str = include_str!("../../assets/site.js");
