//! MCAP recording of evaluation episodes: the file reads back with the `mcap` crate's own
//! reader, message for message (the line world's images; SPP's `/poses` and `/scene`).

use crate::common;

use spp_benchmark::harness::{evaluate, EvalSpec, Workers};
use spp_benchmark::record::mcap::McapRecorder;
use spp_benchmark::record::Recording;
use spp_benchmark::{ObsMode, TaskFactory, TaskMode, TaskRequest};

/// Every (topic, payload) of an MCAP file, read with the `mcap` crate's own reader.
fn read_back(path: &std::path::Path) -> Vec<(String, Vec<u8>)> {
    let bytes = std::fs::read(path).unwrap();
    mcap::MessageStream::new(&bytes)
        .unwrap()
        .map(|m| {
            let m = m.unwrap();
            (m.channel.topic.clone(), m.data.into_owned())
        })
        .collect()
}

#[test]
fn recorded_episodes_read_back_message_for_message() {
    let f = common::line();
    let split = f.split("far").unwrap().clone();
    let options = [("slip".to_string(), "0.2".to_string())].into();
    let request = TaskRequest {
        split: &split,
        mode: TaskMode::Eval,
        obs_mode: ObsMode::Rgb,
        options: &options,
        env: 0,
    };
    let mut pool: Vec<_> = (0..3).map(|_| f.make(&request).unwrap()).collect();
    let spec =
        EvalSpec { task: f.id(), split: "far".into(), episodes: 5, episode_len: 50, greedy: false };
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("eval.mcap");
    let mut recorder = McapRecorder::create(&path, true).unwrap();
    let mut agent = spp_baselines::RandomAgent::new(spp_benchmark::Space::Discrete { n: 3 });
    let summary = {
        let mut rec = Recording { episodes: vec![0, 4], recorder: &mut recorder };
        evaluate(&mut pool, &mut agent, &spec, &Workers::new(1).unwrap(), &mut (), Some(&mut rec))
            .unwrap()
    };
    spp_benchmark::record::Recorder::finish(&mut recorder).unwrap();
    let read = read_back(&path);
    assert_eq!(read, recorder.written, "every message reads back unchanged");
    let steps = read.iter().filter(|(t, _)| t == "/step").count() as u32;
    assert_eq!(steps, summary.episodes[0].length + summary.episodes[4].length);
    assert_eq!(
        read.iter().filter(|(t, _)| t == "/camera/strip").count() as u32,
        steps,
        "one image per step"
    );
    let first: serde_json::Value = serde_json::from_slice(&read[0].1).unwrap();
    assert_eq!((first["event"].as_str(), first["index"].as_u64()), (Some("begin"), Some(0)));
    let image: serde_json::Value =
        serde_json::from_slice(&read.iter().find(|(t, _)| t == "/camera/strip").unwrap().1)
            .unwrap();
    assert_eq!(image["format"], "png");
    assert!(!tmp.path().read_dir().unwrap().any(|e| e
        .unwrap()
        .file_name()
        .to_string_lossy()
        .contains(".tmp-")));
}

#[test]
fn spp_poses_and_scene_messages_read_back_unchanged() {
    let f = spp_tasks::spp::SppFactory::new().unwrap();
    let split = f.split("pos-ood").unwrap().clone();
    let options = Default::default();
    let request = TaskRequest {
        split: &split,
        mode: TaskMode::Eval,
        obs_mode: ObsMode::State,
        options: &options,
        env: 0,
    };
    let mut pool: Vec<_> = (0..2).map(|_| f.make(&request).unwrap()).collect();
    let spec = EvalSpec {
        task: f.id(),
        split: "pos-ood".into(),
        episodes: 2,
        episode_len: 300,
        greedy: false,
    };
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("spp.mcap");
    let mut recorder = McapRecorder::create(&path, true).unwrap();
    let mut oracle = f.oracle(&common::spec_of(&f)).unwrap();
    let summary = {
        let mut rec = Recording { episodes: vec![1], recorder: &mut recorder };
        evaluate(
            &mut pool,
            oracle.as_mut(),
            &spec,
            &Workers::new(1).unwrap(),
            &mut (),
            Some(&mut rec),
        )
        .unwrap()
    };
    spp_benchmark::record::Recorder::finish(&mut recorder).unwrap();
    let read = read_back(&path);
    assert_eq!(read, recorder.written, "every message reads back unchanged");
    let count = |topic: &str| read.iter().filter(|(t, _)| t == topic).count() as u32;
    assert!(summary.episodes[1].success);
    assert_eq!(count("/poses"), summary.episodes[1].length);
    assert_eq!(count("/scene"), summary.episodes[1].length);
    let poses: serde_json::Value =
        serde_json::from_slice(&read.iter().find(|(t, _)| t == "/poses").unwrap().1).unwrap();
    let goal = poses["primitives"].as_array().unwrap().iter().find(|p| p["name"] == "goal");
    assert_eq!(goal.unwrap()["shape"]["type"], "sphere", "{poses}");
}
