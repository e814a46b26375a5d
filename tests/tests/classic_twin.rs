//! The physics twin over a sample of the shared classic mazes, against the
//! grid twin: at least 19 of the sample's 20 complete cleanly (search, a
//! fast run on the brain's plan, no wall contact, no lost step, no touch;
//! the whole classic set is 95 % clean, see README), and on each clean
//! one the mouse drives the same cells in the same order as the grid
//! twin's brain decides with the same settings: the unchanged firmware,
//! seen by two twins; the peak lateral acceleration of each clean one
//! stays under the grip margin. All of the mazes: `mousetwin batch`.

use firmware_core::Cell;
use mousetwin::mazefile::MazeFile;
use mousetwin::twin::TwinReport;
use mousetwin::{grid, scene, twin};

/// The cells the axle passed through, in order, each once per visit.
fn cells_driven(r: &TwinReport) -> Vec<Cell> {
    let mut cells: Vec<Cell> = Vec::new();
    for c in r.trajectory.iter().filter_map(|p| p.cell()) {
        if cells.last() != Some(&c) {
            cells.push(c);
        }
    }
    cells
}

#[test]
fn a_classic_sample_completes_cleanly_on_the_grid_twins_cells() {
    let Some(mazes) = mousetwin_tests::read_shared("classic") else {
        return;
    };
    // Every 21st solvable maze in name order: 20 of the 415.
    let sample: Vec<MazeFile> = mazes
        .into_iter()
        .filter(|m| grid::true_shortest(m).is_some())
        .step_by(21)
        .collect();
    assert_eq!(sample.len(), 20);
    let base = scene::builtin();
    let settings = grid::Settings::of(&base);
    let results: Vec<(MazeFile, TwinReport)> = std::thread::scope(|s| {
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
                            (maze.clone(), r)
                        })
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        halves.into_iter().flat_map(|h| h.join().unwrap()).collect()
    });
    let clean = |r: &TwinReport| r.ok() && r.contacts == 0 && r.lost_steps == 0 && r.touches == 0;
    let failed: Vec<String> = results
        .iter()
        .filter(|(_, r)| !clean(r))
        .map(|(m, r)| format!("{}: {:?}, {} contacts", m.name, r.failure, r.contacts))
        .collect();
    assert!(failed.len() <= 1, "{failed:#?}");
    for (maze, r) in results.iter().filter(|(_, r)| clean(r)) {
        let g = grid::run(maze, base.strategy, &settings).unwrap();
        let timed = g.timed.as_ref().expect("the grid twin plans a fast run");
        let mut want = g.trajectory.clone();
        want.extend(&timed.path[1..]);
        let got = cells_driven(r);
        if let Some(k) = (0..got.len().max(want.len())).find(|&k| got.get(k) != want.get(k)) {
            let around = |v: &[Cell]| v[k.saturating_sub(3)..(k + 3).min(v.len())].to_vec();
            panic!(
                "{}: cell {k} of {} driven differs from the grid twin's {} (search, then the \
                 fast run): driven {:?}, grid {:?}",
                maze.name,
                got.len(),
                want.len(),
                around(&got),
                around(&want)
            );
        }
        let fast = r.runs.last().unwrap();
        assert_eq!(
            (fast.kind, fast.cells),
            ("fast", timed.cells),
            "{}",
            maze.name
        );
        // Issue 12: the tyres are asked for no more than the grip margin,
        // on straights (where posture corrections made the body ring in
        // yaw) as in turns.
        assert!(
            r.peak_lateral_mu_g < base.robot.grip_margin,
            "{}: peak lateral {:.3} μ·g",
            maze.name,
            r.peak_lateral_mu_g
        );
    }
}
