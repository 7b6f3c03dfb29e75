//! Recording SPP from the command line: `--record-rerun` writes an .rrd file that rerun's own
//! decoder reads back (camera images, the 3-D scene, scalar series, training curves), and
//! `--record-mcap` writes `/poses` and Foxglove `/scene` messages beside every step.

use crate::common;

use std::collections::BTreeMap;
use std::io::BufReader;

use rerun::external::re_log_encoding::DecoderApp;
use rerun::log::{Chunk, LogMsg};

/// Rows per entity path in an .rrd file, decoded with rerun's own reader.
fn rrd_rows(path: &std::path::Path) -> BTreeMap<String, usize> {
    let file = std::fs::File::open(path).unwrap();
    let mut rows = BTreeMap::new();
    for msg in DecoderApp::decode_lazy(BufReader::new(file)) {
        if let LogMsg::ArrowMsg(_, arrow) = msg.expect("a valid rrd message") {
            let chunk = Chunk::from_arrow_msg(&arrow).expect("a valid chunk");
            let path = chunk.entity_path().to_string();
            *rows.entry(path.trim_start_matches('/').to_string()).or_insert(0) += chunk.num_rows();
        }
    }
    rows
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

    let rows = rrd_rows(&rrd);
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
    let leftovers: Vec<_> = std::fs::read_dir(tmp.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".tmp-"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
}
