//! The simulator stack a task runs on, for `run.json`'s provenance.

use super::render::RenderPool;
use std::collections::BTreeMap;

/// The physics engine version and, when `renderer` is given, the render adapter and driver.
pub fn provenance(renderer: Option<&RenderPool>) -> BTreeMap<String, String> {
    let mut p = BTreeMap::from([("physics".to_string(), "rapier3d 0.36".to_string())]);
    if let Some(a) = renderer.and_then(|r| r.adapter().ok()) {
        p.insert("render_adapter".into(), a.name);
        p.insert("render_driver".into(), a.driver);
    }
    p
}
