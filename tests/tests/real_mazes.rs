//! The grid twin over the real competition mazes of `../shared/mazes`.

use firmware_core::{Outcome, Strategy};
use mousetwin::maze;
use mousetwin::study::compare;
use mousetwin_tests::{read_shared, shared_mazes};

#[test]
fn every_algorithm_solves_every_solvable_classic_maze_and_optimal_is_proven_and_short() {
    let Some(mazes) = read_shared("classic") else {
        return;
    };
    assert!(mazes.len() >= 400, "{} mazes", mazes.len());
    let reports: Vec<_> = compare::run_strategies(&mazes, &Strategy::ALL, || {})
        .into_iter()
        .map(|r| r.unwrap())
        .collect();
    for s in Strategy::ALL {
        let rs: Vec<_> = reports.iter().filter(|r| r.algorithm == s.name()).collect();
        let no_path: Vec<_> = rs.iter().filter(|r| r.outcome == Outcome::NoPath).collect();
        assert_eq!(
            no_path.len(),
            2,
            "{}: {:?}",
            s.name(),
            no_path.iter().map(|r| &r.maze).collect::<Vec<_>>()
        );
        for r in &no_path {
            assert_eq!(
                r.true_shortest,
                None,
                "{} said no path on a solvable maze {}",
                s.name(),
                r.maze
            );
            assert_eq!(
                r.trajectory.last(),
                r.trajectory.first(),
                "back at the start"
            );
        }
        for r in rs.iter().filter(|r| r.true_shortest.is_some()) {
            assert_eq!(r.outcome, Outcome::Solved, "{} on {}", s.name(), r.maze);
            assert_eq!(
                r.trajectory.last(),
                r.trajectory.first(),
                "{} ends at the start",
                r.maze
            );
        }
    }
    let optimal: Vec<_> = reports
        .iter()
        .filter(|r| r.algorithm == "optimal" && r.outcome == Outcome::Solved)
        .collect();
    assert!(
        optimal.iter().all(|r| r.is_shortest),
        "optimal proves the shortest path on every maze"
    );
    let cells: Vec<f64> = optimal.iter().map(|r| r.search_cells as f64).collect();
    let s = compare::summarise(&cells).unwrap();
    println!(
        "optimal whole search: median {} mean {:.1} p90 {}",
        s.median, s.mean, s.p90
    );
    assert!(
        s.median <= 322.0,
        "MazeLib's median is 322 cells; ours is {}",
        s.median
    );
    // flood-frl also proves its path (thesis §3.6: repeat until both maps agree).
    assert!(
        reports
            .iter()
            .filter(|r| r.algorithm == "flood-frl" && r.outcome == Outcome::Solved)
            .all(|r| r.is_shortest)
    );
}

#[test]
fn half_size_mazes_run_on_the_same_code_path() {
    let Some(mazes) = read_shared("halfsize") else {
        return;
    };
    assert!(mazes.iter().any(|m| m.maze.width() == 32));
    for r in compare::run_strategies(&mazes, &[Strategy::Optimal], || {}) {
        let r = r.unwrap();
        match r.true_shortest {
            Some(_) => assert!(r.is_shortest, "{}", r.maze),
            None => assert_eq!(r.outcome, Outcome::NoPath, "{}", r.maze),
        }
    }
}

#[test]
fn kerikun_mazes_are_read_and_solved_where_fully_known() {
    let Some(dir) = shared_mazes("kerikun") else {
        return;
    };
    let paths = maze::maze_paths(&[dir]).unwrap();
    let mut solved = 0;
    for (path, r) in paths.iter().zip(maze::read_all(&paths)) {
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        match r {
            // 64 × 64 is larger than the firmware's 32 × 32 storage.
            Err(e) => assert!(name.starts_with("64"), "{name}: {e}"),
            Ok(m) if !m.maze.is_complete() => {
                let e = mousetwin::grid::run(
                    &m,
                    Strategy::Optimal,
                    &mousetwin::grid::Settings::builtin(),
                )
                .unwrap_err();
                assert!(e.to_string().contains("unknown walls"), "{e}");
            }
            Ok(m) => {
                let r = mousetwin::grid::run(
                    &m,
                    Strategy::Optimal,
                    &mousetwin::grid::Settings::builtin(),
                )
                .unwrap();
                if r.true_shortest.is_some() {
                    assert!(r.is_shortest, "{name}");
                    solved += 1;
                }
            }
        }
    }
    assert!(solved > 50, "{solved}");
}
