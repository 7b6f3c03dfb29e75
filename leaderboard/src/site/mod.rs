//! The results as a static web site (`spp-bench site`): the leaderboard with sortable,
//! filterable tables, a page per entry and per run with hoverable curves, and a page per task
//! with the agent's view of each split. Plain HTML, CSS and a few lines of JavaScript, no
//! server and no network at view time.
//!
//! The site is written into a temporary folder beside `OUT`, its links checked, and only then
//! moved into place: a failed build leaves the previous site (or nothing), never half a site.

mod assets;
mod board_page;
mod build;
mod chart;
mod compare_page;
mod curves;
mod entry_page;
mod html;
mod links;
mod run_page;
mod task_page;
mod types;

pub use crate::axis_ticks::thousands;
pub use build::write_site;
pub use links::broken_links;
pub(crate) use types::Page;
pub use types::{Media, SiteError, SiteInput, SiteRun, SplitInfo, TaskInfo, WrittenSite};

#[cfg(test)]
mod tests;
