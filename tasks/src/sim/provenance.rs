//! The simulator stack a task runs on, for `run.json`'s provenance.

use std::collections::BTreeMap;
use std::sync::Mutex;

use super::render::Renderer;

/// The physics engine version and, when `renderer` is given, the render adapter and driver.
pub fn provenance(renderer: Option<&Mutex<Renderer>>) -> BTreeMap<String, String> {
    let mut p = BTreeMap::from([("physics".to_string(), "rapier3d 0.36".to_string())]);
    if let Some(r) = renderer {
        let r = r.lock().unwrap_or_else(|e| e.into_inner());
        let a = r.adapter();
        p.insert("render_adapter".into(), a.name.clone());
        p.insert("render_driver".into(), a.driver.clone());
    }
    p
}
