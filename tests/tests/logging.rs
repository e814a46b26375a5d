//! A run recorded to MCAP and read back with the `mcap` crate: every
//! channel, its schema, the message counts, and the last wall map equal to
//! the firmware's final map.

use std::collections::BTreeMap;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use foxglove::messages as fg;
use mousetwin::log::mcap::{McapLog, wall_map_bytes};
use mousetwin::log::record::Recorder;
use mousetwin::scene;
use mousetwin::twin::{self, Options};
use prost::Message;

const CHANNELS: [(&str, &str); 13] = [
    ("/maze", "foxglove.SceneUpdate"),
    ("/mouse/pose", "foxglove.PoseInFrame"),
    ("/firmware/pose", "foxglove.PoseInFrame"),
    ("/tf", "foxglove.FrameTransform"),
    ("/mouse/outline", "foxglove.SceneUpdate"),
    ("/wheels", "foxglove.JointStates"),
    ("/drive", "drive.Drive"),
    ("/ir", "foxglove.SceneUpdate"),
    ("/firmware/wall_map", "foxglove.Grid"),
    ("/firmware/walls", "foxglove.SceneUpdate"),
    ("/firmware/step_map", "foxglove.Grid"),
    ("/events", "foxglove.Log"),
    ("/mouse/annotations", "foxglove.SceneUpdate"),
];

fn record(loaded: &scene::Loaded, stop: Option<&AtomicBool>) -> (twin::TwinReport, Vec<u8>) {
    // Tests run in parallel: each recording its own file.
    static NEXT: AtomicUsize = AtomicUsize::new(0);
    let path = std::env::temp_dir().join(format!(
        "mousetwin-logging-{}-{}.mcap",
        std::process::id(),
        NEXT.fetch_add(1, Ordering::Relaxed)
    ));
    let mut log = McapLog::create(&path).unwrap();
    let report = twin::run_with(
        loaded,
        Options {
            recorders: vec![&mut log],
            stop,
            ..Options::default()
        },
    )
    .unwrap();
    log.finish().unwrap();
    let bytes = std::fs::read(&path).unwrap();
    std::fs::remove_file(&path).unwrap();
    (report, bytes)
}

#[test]
fn a_recorded_run_reads_back_with_every_channel_and_the_final_wall_map() {
    let loaded = scene::builtin();
    let (report, bytes) = record(&loaded, None);
    assert!(report.ok(), "{:?}", report.failure);

    let summary = mcap::Summary::read(&bytes)
        .unwrap()
        .expect("a summary section");
    let stats = summary.stats.as_ref().expect("statistics");
    assert!(!summary.chunk_indexes.is_empty(), "chunked");
    assert!(
        summary.chunk_indexes.iter().all(|c| c.compression == "lz4"),
        "compressed"
    );
    let mut counts: BTreeMap<String, u64> = BTreeMap::new();
    for (id, channel) in &summary.channels {
        let schema = channel.schema.as_ref().expect("every channel has a schema");
        let want = CHANNELS
            .iter()
            .find(|(topic, _)| *topic == channel.topic)
            .unwrap_or_else(|| panic!("unexpected channel {}", channel.topic));
        assert_eq!(schema.name, want.1, "{}", channel.topic);
        assert_eq!(schema.encoding, "protobuf");
        assert_eq!(channel.message_encoding, "protobuf");
        counts.insert(
            channel.topic.clone(),
            stats.channel_message_counts.get(id).copied().unwrap_or(0),
        );
    }
    assert_eq!(counts.len(), CHANNELS.len(), "{counts:?}");

    // One frame every 10 ms of simulated time, on every per-frame channel
    // (the trajectory also holds the start pose).
    let frames = report.trajectory.len() as u64 - 1;
    for topic in ["/mouse/pose", "/tf", "/wheels", "/drive", "/ir"] {
        assert_eq!(counts[topic], frames, "{topic}");
    }
    // The believed pose changes only at the firmware's decisions: it is
    // written then (a frame on or after each, one cell at a time).
    let cells: u64 = report.runs.iter().map(|r| r.cells as u64).sum();
    assert!(
        (cells..frames / 10).contains(&counts["/firmware/pose"]),
        "{} believed poses for {cells} cells of timed runs",
        counts["/firmware/pose"]
    );
    assert_eq!(counts["/maze"], 1);
    assert_eq!(counts["/mouse/outline"], 1);
    // The map grows cell by cell: many changes, far fewer than frames.
    assert_eq!(counts["/firmware/wall_map"], counts["/firmware/walls"]);
    assert!((20..frames / 10).contains(&counts["/firmware/wall_map"]));
    assert!(counts["/firmware/step_map"] > 5);
    // Run start and goal for each timed run, and the end.
    assert_eq!(counts["/events"], 2 * report.runs.len() as u64 + 1);
    // No mms mouse drove this run: it annotated nothing.
    assert_eq!(counts["/mouse/annotations"], 0);

    let mut last_map = None;
    let mut last_time = 0;
    let mut events = Vec::new();
    for message in mcap::MessageStream::new(&bytes).unwrap() {
        let message = message.unwrap();
        assert!(message.log_time >= last_time || message.channel.topic == "/events");
        if message.channel.topic != "/events" {
            last_time = message.log_time;
        }
        match message.channel.topic.as_str() {
            "/firmware/wall_map" => last_map = Some(fg::Grid::decode(&message.data[..]).unwrap()),
            "/events" => events.push(fg::Log::decode(&message.data[..]).unwrap().message),
            _ => {}
        }
    }
    let map = last_map.unwrap();
    assert_eq!(map.column_count, 16);
    assert_eq!(
        map.data.as_ref(),
        wall_map_bytes(&report.known_walls).as_slice()
    );
    assert_eq!(events.first().map(String::as_str), Some("search run start"));
    assert_eq!(events.last().map(String::as_str), Some("run end"));
    // Simulated time, not the host's: the last frame is at the maze time.
    assert!(last_time as f64 / 1e9 <= report.maze_time_s + 1e-9);
    assert!(last_time as f64 / 1e9 > report.maze_time_s - 0.011);

    let metadata: Vec<_> = summary
        .metadata_indexes
        .iter()
        .map(|m| m.name.clone())
        .collect();
    assert_eq!(metadata, ["mousetwin"]);
    let record = mcap::read::metadata(&bytes, &summary.metadata_indexes[0]).unwrap();
    assert_eq!(record.metadata["seed"], loaded.scene.seed.to_string());
    assert_eq!(record.metadata["maze"], report.maze);
    assert_eq!(record.metadata["version"], env!("CARGO_PKG_VERSION"));
}

#[test]
fn a_stopped_run_still_leaves_a_finished_file() {
    let stop = AtomicBool::new(true);
    let (report, bytes) = record(&scene::builtin(), Some(&stop));
    assert!(
        report
            .failure
            .as_deref()
            .is_some_and(|f| f.starts_with("interrupted")),
        "{:?}",
        report.failure
    );
    let summary = mcap::Summary::read(&bytes)
        .unwrap()
        .expect("a summary section");
    assert_eq!(summary.channels.len(), CHANNELS.len());
    let count = mcap::MessageStream::new(&bytes).unwrap().count();
    assert!(count > 0);
}

#[test]
fn a_recorded_grid_run_holds_every_cell_it_stopped_in_and_a_true_map() {
    use firmware_core::{Dir, Side};
    let file = mousetwin::mazefile::parse(
        include_str!("../../scenes/mazes/twin-2013.txt"),
        "twin-2013.txt",
        mousetwin::mazefile::Format::Mazefiles,
    )
    .unwrap();
    let path = std::env::temp_dir().join(format!("mousetwin-grid-{}.mcap", std::process::id()));
    let mut log = McapLog::create(&path).unwrap();
    let report = mousetwin::grid::run_logged(
        &file,
        firmware_core::Strategy::Optimal,
        &mousetwin::grid::Settings::builtin(),
        &mut [&mut log],
    )
    .unwrap();
    log.finish().unwrap();
    let bytes = std::fs::read(&path).unwrap();
    std::fs::remove_file(&path).unwrap();

    let mut poses = 0;
    let mut last_map = None;
    for message in mcap::MessageStream::new(&bytes).unwrap() {
        let message = message.unwrap();
        match message.channel.topic.as_str() {
            "/mouse/pose" => poses += 1,
            "/firmware/wall_map" => last_map = Some(fg::Grid::decode(&message.data[..]).unwrap()),
            _ => {}
        }
    }
    // The start and every stop of the search (its trajectory), then at
    // least one and at most one per cell for the fast run's moves.
    let fast = report.timed.as_ref().unwrap();
    let searched = report.trajectory.len();
    assert!(
        (searched + 1..=searched + fast.cells as usize).contains(&poses),
        "{poses} poses, {searched} search stops, {} fast cells",
        fast.cells
    );
    // What the firmware knew is what the maze has.
    let map = last_map.unwrap();
    let mut known = 0;
    for c in file.maze.cells() {
        let i = 2 * (c.y as usize * file.maze.width() + c.x as usize);
        let (walls, mask) = (map.data[i], map.data[i + 1]);
        for (bit, d) in [Dir::North, Dir::East, Dir::South, Dir::West]
            .into_iter()
            .enumerate()
        {
            if mask & (1 << bit) != 0 {
                known += 1;
                // The thesis' wall byte: a set bit is an open side.
                let open = walls & (1 << bit) != 0;
                assert_eq!(open, file.maze.side(c, d) == Side::Open, "{c:?} {d:?}");
            }
        }
    }
    assert!(known > 200, "{known} sides known");
}

#[test]
fn the_same_scene_and_seed_give_a_byte_identical_mcap_file() {
    let mut loaded = scene::builtin();
    loaded.scene.time_limit_s = 12.0;
    let (_, a) = record(&loaded, None);
    let (_, b) = record(&loaded, None);
    assert!(a.len() > 10_000);
    assert!(a == b, "two recordings of one scene and seed differ");
    loaded.scene.seed += 1;
    let (_, c) = record(&loaded, None);
    assert!(a != c, "the seed drives the sensor noise, so the log");
}

/// The schemas each panel of the shipped Foxglove layout draws.
fn accepted(panel: &str) -> &'static [&'static str] {
    match panel {
        "3D" => &[
            "foxglove.SceneUpdate",
            "foxglove.FrameTransform",
            "foxglove.Grid",
            "foxglove.PoseInFrame",
        ],
        "RosOut" => &["foxglove.Log"],
        _ => &[],
    }
}

#[test]
fn the_foxglove_layout_names_only_topics_the_run_records_with_schemas_its_panels_draw() {
    let layout: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(
            mousetwin_tests::repo_root().join("tools/foxglove/mousetwin.json"),
        )
        .unwrap(),
    )
    .unwrap();
    let (_, bytes) = record(&scene::builtin(), None);
    let summary = mcap::Summary::read(&bytes).unwrap().expect("a summary");
    let schema_of: BTreeMap<String, (String, Vec<u8>)> = summary
        .channels
        .values()
        .map(|c| {
            let s = c.schema.as_ref().expect("every channel has a schema");
            (c.topic.clone(), (s.name.clone(), s.data.to_vec()))
        })
        .collect();
    let mut named = 0;
    for (id, config) in layout["configById"].as_object().unwrap() {
        let panel = id.split('!').next().unwrap();
        let mut topics: Vec<(String, Option<String>)> = Vec::new();
        if let Some(t) = config["topics"].as_object() {
            topics.extend(t.keys().map(|k| (k.clone(), None)));
        }
        for p in config["paths"].as_array().into_iter().flatten() {
            let (topic, field) = p["value"].as_str().unwrap().split_once('.').unwrap();
            topics.push((topic.to_string(), Some(field.to_string())));
        }
        if let Some(t) = config["topicToRender"].as_str() {
            topics.push((t.to_string(), None));
        }
        assert!(!topics.is_empty(), "{id} names no topic");
        for (topic, field) in topics {
            let (schema, data) = schema_of
                .get(&topic)
                .unwrap_or_else(|| panic!("{id}: {topic} is not in the run's MCAP"));
            match field {
                // A plot reads a field: the message's schema must have it.
                Some(field) => assert!(
                    data.windows(field.len()).any(|w| w == field.as_bytes()),
                    "{id}: {schema} has no field {field}"
                ),
                None => assert!(
                    accepted(panel).contains(&schema.as_str()),
                    "{id}: the {panel} panel does not draw {schema} ({topic})"
                ),
            }
            named += 1;
        }
    }
    assert!(named >= 12, "{named} topics named");
    // Every panel the layout arranges is configured.
    let arranged = layout["layout"].to_string();
    for id in layout["configById"].as_object().unwrap().keys() {
        assert!(
            arranged.contains(&format!("\"{id}\"")),
            "{id} is not placed"
        );
    }
}
