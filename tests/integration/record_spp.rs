//! Recording SPP from the command line: `--record-rerun` writes an .rrd file that rerun's own
//! decoder reads back (camera images, the 3-D scene, scalar series, training curves), and
//! `--record-mcap` writes `/poses` and Foxglove `/scene` messages beside every step.

use crate::common;

use std::collections::BTreeMap;
use std::io::BufReader;

use rerun::external::re_log_encoding::DecoderApp;
use rerun::log::{Chunk, LogMsg};

/// What an .rrd file holds, decoded with rerun's own reader: rows per entity path of the
/// recording, the timelines of each, the blueprint's entity paths, and its activation.
#[derive(Default)]
struct Rrd {
    rows: BTreeMap<String, usize>,
    timelines: BTreeMap<String, std::collections::BTreeSet<String>>,
    blueprint_paths: Vec<String>,
    activated: Vec<(bool, bool)>,
}

fn read_rrd(path: &std::path::Path) -> Rrd {
    let file = std::fs::File::open(path).unwrap();
    let mut rrd = Rrd::default();
    for msg in DecoderApp::decode_lazy(BufReader::new(file)) {
        match msg.expect("a valid rrd message") {
            LogMsg::ArrowMsg(store, arrow) => {
                let chunk = Chunk::from_arrow_msg(&arrow).expect("a valid chunk");
                let path = chunk.entity_path().to_string().trim_start_matches('/').to_string();
                if store.kind() == rerun::StoreKind::Blueprint {
                    rrd.blueprint_paths.push(path);
                    continue;
                }
                *rrd.rows.entry(path.clone()).or_insert(0) += chunk.num_rows();
                let names = chunk.timelines().keys().map(|t| t.to_string());
                rrd.timelines.entry(path).or_default().extend(names);
            }
            LogMsg::BlueprintActivationCommand(cmd) => {
                rrd.activated.push((cmd.make_active, cmd.make_default));
            }
            LogMsg::SetStoreInfo(_) => {}
        }
    }
    rrd
}

#[test]
fn spp_run_writes_a_valid_rrd_and_mcap_poses() {
    let tmp = tempfile::tempdir().unwrap();
    let (rrd, mcap_path) = (tmp.path().join("x.rrd"), tmp.path().join("x.mcap"));
    let out = common::bench(&[
        "run",
        "--task",
        "spp",
        "--split",
        "train",
        "--obs-mode",
        "rgb",
        "--regime",
        "ours-std",
        "--train-steps",
        "640",
        "--eval-every",
        "640",
        "--episodes",
        "2",
        "--envs",
        "4",
        "--record-episodes",
        "1",
        "--quiet",
        "--out",
        tmp.path().to_str().unwrap(),
        "--record-rerun",
        rrd.to_str().unwrap(),
        "--record-mcap",
        mcap_path.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", common::stderr(&out));

    let bytes = std::fs::read(&mcap_path).unwrap();
    let mut by_topic: BTreeMap<String, Vec<serde_json::Value>> = BTreeMap::new();
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        let v = if m.channel.topic.starts_with("/camera") {
            serde_json::Value::Null
        } else {
            serde_json::from_slice(&m.data).unwrap()
        };
        by_topic.entry(m.channel.topic.clone()).or_default().push(v);
    }
    let steps = by_topic["/step"].len();
    assert!(steps > 10, "the oracle needs tens of steps: {steps}");
    assert_eq!(by_topic["/poses"].len(), steps, "one pose message per step");
    assert_eq!(by_topic["/scene"].len(), steps);
    let names: Vec<&str> = by_topic["/poses"][0]["primitives"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["name"].as_str().unwrap())
        .collect();
    for part in ["object", "container", "table/top", "goal"] {
        assert!(names.contains(&part), "{part} in {names:?}");
    }
    assert!(names.iter().any(|n| n.starts_with("robot/")), "{names:?}");
    let first = &by_topic["/poses"][0]["primitives"];
    let last = &by_topic["/poses"][steps - 1]["primitives"];
    let object_at = |ps: &serde_json::Value| {
        ps.as_array().unwrap().iter().find(|p| p["name"] == "object").unwrap()["position"].clone()
    };
    assert_ne!(object_at(first), object_at(last), "the oracle moved the object");
    assert!(!by_topic["/scene"][0]["entities"][0]["cubes"].as_array().unwrap().is_empty());

    let file = read_rrd(&rrd);
    let rows = &file.rows;
    let get = |k: &str| rows.get(k).copied().unwrap_or(0);
    assert_eq!(get("eval/train/0001/camera/wrist"), steps, "one image per step: {rows:?}");
    assert_eq!(get("eval/train/0001/reward"), steps);
    assert!(
        get("eval/train/0001/world/object/boxes")
            + get("eval/train/0001/world/object/cylinders")
            + get("eval/train/0001/world/object/spheres")
            >= steps,
        "{rows:?}"
    );
    assert!(get("eval/train/0001/world/goal/spheres") >= steps);
    assert!(get("train/resets") > 4, "training curves are recorded: {rows:?}");
    assert!(get("train/success/task") > 0);
    assert_eq!(get("eval_success/train"), 1, "one evaluation checkpoint");
    assert!(rows.keys().all(|k| !k.starts_with("eval/train/0000")), "only episode 1 is recorded");
    // One timeline for the viewer to show curves and episodes at once: every entity is on
    // `env_steps` (static data, the recording's properties and the world's axes, is on all);
    // the episode keeps its own `episode` and `step` too.
    for (path, timelines) in file.timelines.iter().filter(|(_, t)| !t.is_empty()) {
        assert!(timelines.contains("env_steps"), "{path} is not on env_steps: {timelines:?}");
        if path.starts_with("eval/train/0001/") {
            assert!(timelines.contains("step") && timelines.contains("episode"), "{path}");
        }
    }
    // The default layout travels with the file, made active and the default: views of the
    // episode and of the curves, the time panel on env_steps.
    assert_eq!(file.activated, [(true, true)], "one blueprint, activated");
    let views = file.blueprint_paths.iter().filter(|p| p.starts_with("view/")).count();
    assert!(views >= 8, "the layout's views: {:?}", file.blueprint_paths);
    assert!(file.blueprint_paths.iter().any(|p| p == "time_panel"), "{:?}", file.blueprint_paths);
    let leftovers: Vec<_> = std::fs::read_dir(tmp.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".tmp-"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
}
