//! The physics twin over a sample of the shared classic mazes: at least
//! 95 % complete cleanly (search, a fast run on the brain's plan, no wall
//! contact, no lost step). All of them: `mousetwin batch`.

use mousetwin::{grid, scene, twin};

#[test]
fn nineteen_of_twenty_classic_mazes_complete_cleanly() {
    let Some(mazes) = mousetwin_tests::read_shared("classic") else {
        return;
    };
    // Every 21st solvable maze in name order: 20 of the 415.
    let sample: Vec<_> = mazes
        .into_iter()
        .filter(|m| grid::true_shortest(m).is_some())
        .step_by(21)
        .collect();
    assert_eq!(sample.len(), 20);
    let base = scene::builtin();
    let results: Vec<(String, bool, String)> = std::thread::scope(|s| {
        let halves: Vec<_> = sample
            .chunks(10)
            .map(|chunk| {
                let base = &base;
                s.spawn(move || {
                    chunk
                        .iter()
                        .map(|maze| {
                            let mut loaded = base.clone();
                            loaded.maze = maze.clone();
                            let r = twin::run(&loaded).expect("a known, solvable maze runs");
                            let clean = r.ok() && r.contacts == 0 && r.lost_steps == 0;
                            (maze.name.clone(), clean, format!("{:?}", r.failure))
                        })
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        halves.into_iter().flat_map(|h| h.join().unwrap()).collect()
    });
    let clean = results.iter().filter(|r| r.1).count();
    for (name, ok, why) in &results {
        if !ok {
            println!("not clean: {name}: {why}");
        }
    }
    assert!(clean >= 19, "{clean} of 20 clean");
}
