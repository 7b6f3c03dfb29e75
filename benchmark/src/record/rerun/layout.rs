//! The recording's default layout (a rerun blueprint, sent with the file and made active), so
//! that opening it shows the recorded evaluation episodes and the training curves at once.
//!
//! rerun shows one timeline at a time for every view, so everything is on `env_steps`: the
//! training curves at the env steps they were measured at, and an evaluation episode recorded
//! at a checkpoint of `T` env steps at `T + step` (the episode plays right after the training it
//! evaluates; no training step happens there). The time panel opens on `env_steps` at its end
//! (following), where the curves are whole and the episodes show their last step; scrubbing the
//! last stretch of the timeline plays the episodes. Each episode also keeps its own `episode`
//! and `step` timelines.
//!
//! The layout is described as data first ([`Layout`]) so that tests can read what it declares;
//! [`Layout::blueprint`] turns it into rerun's blueprint.

use rerun::blueprint::components::{PanelState, PlayState};
use rerun::blueprint::{
    Blueprint, BlueprintPanel, ContainerLike, Horizontal, SelectionPanel, Spatial2DView,
    Spatial3DView, Tabs, TextLogView, TimePanel, TimeSeriesView, Vertical,
};

/// The timeline the layout opens on.
pub const TIMELINE: &str = "env_steps";

/// What a view shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ViewKind {
    /// The 3-D scene.
    Scene3D,
    /// A camera image.
    Camera,
    /// Scalar series against the timeline.
    TimeSeries,
    /// Text log lines.
    TextLog,
}

/// One view of the layout.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ViewSpec {
    /// What it shows.
    pub kind: ViewKind,
    /// Its title.
    pub name: String,
    /// Its origin entity.
    pub origin: String,
    /// Its entity queries (rerun's `+ path/**`, `- path/**` syntax; `$origin` allowed).
    pub contents: Vec<String>,
}

impl ViewSpec {
    fn new(kind: ViewKind, name: &str, origin: &str, contents: &[&str]) -> Self {
        Self {
            kind,
            name: name.to_string(),
            origin: origin.to_string(),
            contents: contents.iter().map(|c| c.to_string()).collect(),
        }
    }
}

/// A recorded evaluation episode: its entity prefix and cameras.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RecordedEpisode {
    /// `eval/<split>/<index>`.
    pub prefix: String,
    /// Camera names (rgb runs), in observation order.
    pub cameras: Vec<String>,
    /// Whether any step had a 3-D scene.
    pub scene: bool,
}

/// The recording's layout: a row per recorded episode group and a row of training curves.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Layout {
    /// Per recorded episode (one tab each when there are several): its views.
    pub episodes: Vec<(String, Vec<ViewSpec>)>,
    /// The training and evaluation curves.
    pub curves: Vec<ViewSpec>,
}

/// The views of one episode: the scene without the room's walls and floor (seen from outside
/// the walls hide the table, and the floor's extent would make the viewer's default eye frame
/// the room instead of the work), its cameras, its reward and success, and its log (the prompt
/// and the episode's start and end).
fn episode_views(e: &RecordedEpisode) -> Vec<ViewSpec> {
    let p = e.prefix.as_str();
    let mut views = Vec::new();
    if e.scene {
        views.push(ViewSpec::new(
            ViewKind::Scene3D,
            &format!("{p}: scene"),
            &format!("{p}/world"),
            &["+ $origin/**", "- $origin/walls/**", "- $origin/floor/**"],
        ));
    }
    for c in &e.cameras {
        views.push(ViewSpec::new(
            ViewKind::Camera,
            &format!("{p}: camera {c}"),
            &format!("{p}/camera/{c}"),
            &["+ $origin/**"],
        ));
    }
    views.push(ViewSpec::new(
        ViewKind::TimeSeries,
        &format!("{p}: reward and success"),
        p,
        &["+ $origin/reward", "+ $origin/success"],
    ));
    views.push(ViewSpec::new(
        ViewKind::TextLog,
        &format!("{p}: prompt and events"),
        p,
        &["+ $origin/prompt", "+ $origin/events"],
    ));
    views
}

/// The curve views: evaluation success per split, training success per goal kind, resets,
/// and the measures (the last two only when they were recorded).
fn curve_views(measures: bool) -> Vec<ViewSpec> {
    let mut v = vec![
        ViewSpec::new(
            ViewKind::TimeSeries,
            "evaluation success per split",
            "eval_success",
            &["+ $origin/**"],
        ),
        ViewSpec::new(
            ViewKind::TimeSeries,
            "training: phase success per goal kind",
            "train/success",
            &["+ $origin/**"],
        ),
        ViewSpec::new(
            ViewKind::TimeSeries,
            "training: resets spent",
            "train/resets",
            &["+ $origin"],
        ),
    ];
    if measures {
        v.push(ViewSpec::new(
            ViewKind::TimeSeries,
            "training: near-irreversibility measures",
            "train/measures",
            &["+ $origin/**"],
        ));
    }
    v
}

impl Layout {
    /// The layout of a recording of `episodes` (and the measures' curves when `measures`).
    pub fn new(episodes: &[RecordedEpisode], measures: bool) -> Self {
        Self {
            episodes: episodes.iter().map(|e| (e.prefix.clone(), episode_views(e))).collect(),
            curves: curve_views(measures),
        }
    }

    /// rerun's blueprint of the layout: the episodes above (tabs when there are several), the
    /// curves below, the time panel on [`TIMELINE`] following its end, the side panels
    /// collapsed so the views get the window.
    pub fn blueprint(&self) -> Blueprint {
        // The scene gets twice the width of every other view of its row.
        let row = |views: &[ViewSpec]| {
            let items: Vec<ContainerLike> = views.iter().map(view).collect();
            let shares: Vec<f32> =
                views.iter().map(|v| if v.kind == ViewKind::Scene3D { 2.0 } else { 1.0 }).collect();
            Horizontal::new(items).with_column_shares(shares)
        };
        let mut rows = Vec::new();
        match self.episodes.as_slice() {
            [] => {}
            [(_, views)] => rows.push(row(views).into()),
            many => rows.push(
                Tabs::new(
                    many.iter().map(|(name, views)| row(views).with_name(name.clone()).into()),
                )
                .into(),
            ),
        }
        rows.push(row(&self.curves).into());
        let shares = if rows.len() == 2 { vec![3.0, 2.0] } else { vec![1.0] };
        Blueprint::new(Vertical::new(rows).with_row_shares(shares))
            .with_auto_views(false)
            .with_blueprint_panel(BlueprintPanel::new().with_state(PanelState::Collapsed))
            .with_selection_panel(SelectionPanel::new().with_state(PanelState::Collapsed))
            .with_time_panel(
                TimePanel::new()
                    .with_timeline(TIMELINE)
                    .with_play_state(PlayState::Following)
                    .with_state(PanelState::Collapsed),
            )
    }
}

fn view(v: &ViewSpec) -> ContainerLike {
    let contents = v.contents.clone();
    match v.kind {
        ViewKind::Scene3D => Spatial3DView::new(&v.name)
            .with_origin(v.origin.as_str())
            .with_contents(contents)
            .into(),
        ViewKind::Camera => Spatial2DView::new(&v.name)
            .with_origin(v.origin.as_str())
            .with_contents(contents)
            .into(),
        ViewKind::TimeSeries => TimeSeriesView::new(&v.name)
            .with_origin(v.origin.as_str())
            .with_contents(contents)
            .into(),
        ViewKind::TextLog => {
            TextLogView::new(&v.name).with_origin(v.origin.as_str()).with_contents(contents).into()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn episode(prefix: &str, cameras: &[&str]) -> RecordedEpisode {
        RecordedEpisode {
            prefix: prefix.into(),
            cameras: cameras.iter().map(|c| c.to_string()).collect(),
            scene: true,
        }
    }

    #[test]
    fn an_episode_gets_its_scene_without_walls_its_cameras_series_and_log_above_the_curves() {
        let layout = Layout::new(&[episode("eval/train/0001", &["wrist"])], true);
        let [(name, views)] = layout.episodes.as_slice() else { panic!("{layout:?}") };
        assert_eq!(name, "eval/train/0001");
        let kinds: Vec<ViewKind> = views.iter().map(|v| v.kind).collect();
        assert_eq!(
            kinds,
            [ViewKind::Scene3D, ViewKind::Camera, ViewKind::TimeSeries, ViewKind::TextLog]
        );
        assert_eq!(views[0].origin, "eval/train/0001/world");
        assert!(views[0].contents.contains(&"- $origin/walls/**".to_string()));
        assert!(views[0].contents.contains(&"- $origin/floor/**".to_string()));
        assert_eq!(views[1].origin, "eval/train/0001/camera/wrist");
        assert!(views[3].contents.contains(&"+ $origin/prompt".to_string()));
        let origins: Vec<&str> = layout.curves.iter().map(|v| v.origin.as_str()).collect();
        assert_eq!(origins, ["eval_success", "train/success", "train/resets", "train/measures"]);
        assert!(layout.curves.iter().all(|v| v.kind == ViewKind::TimeSeries));
        // Without measures (a regime that measures nothing) there is no empty measures view.
        assert_eq!(Layout::new(&[], false).curves.len(), 3);
    }

    #[test]
    fn several_episodes_get_one_set_of_views_each() {
        let layout = Layout::new(
            &[episode("eval/train/0000", &[]), episode("eval/pos-ood/0000", &[])],
            false,
        );
        assert_eq!(layout.episodes.len(), 2);
        assert!(layout.episodes.iter().all(|(_, v)| v.len() == 3), "{layout:?}");
        // The blueprint builds (it is only checked by the viewer, in the browser check).
        let _ = layout.blueprint();
    }
}
