//! The rules of a legal classic maze, each checked and reported on its own.

use firmware_core::{Cell, CellSet, Dir, Side, StepMap, UNREACHABLE, Unknown};

use crate::mazefile::MazeFile;

/// One rule and whether the maze keeps it.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct RuleCheck {
    /// Short name of the rule.
    pub rule: &'static str,
    /// Whether the maze keeps it.
    pub ok: bool,
    /// What was found (where it fails, the first offending places).
    pub detail: String,
}

/// Checks the rules of a legal classic maze: enclosed; the start has three
/// walls; one entrance to the goal area; every post but the goal centre
/// touches a wall; no unreachable cell. A broken rule is a warning: the
/// twin can still run such a maze.
pub fn validate(file: &MazeFile) -> Vec<RuleCheck> {
    let m = &file.maze;
    let mut checks = Vec::new();
    checks.push(RuleCheck {
        rule: "enclosed",
        ok: file.enclosed,
        detail: if file.enclosed {
            "outer wall complete".into()
        } else {
            "gap in the outer wall".into()
        },
    });
    let unknown = m.cells().filter(|&c| !m.is_fully_known(c)).count();
    checks.push(RuleCheck {
        rule: "fully known",
        ok: unknown == 0,
        detail: format!("{unknown} cells with unknown walls"),
    });
    let start_walls = Dir::ALL
        .iter()
        .filter(|&&d| m.side(file.start, d) == Side::Wall)
        .count();
    checks.push(RuleCheck {
        rule: "start has three walls",
        ok: start_walls == 3,
        detail: format!(
            "start ({}, {}) has {start_walls} walls",
            file.start.x, file.start.y
        ),
    });
    let entrances: Vec<String> = file
        .goals
        .iter()
        .flat_map(|g| Dir::ALL.map(move |d| (g, d)))
        .filter(|&(g, d)| {
            m.side(g, d) != Side::Wall && m.neighbour(g, d).is_some_and(|n| !file.goals.contains(n))
        })
        .map(|(g, d)| format!("({}, {}) {d:?}", g.x, g.y))
        .collect();
    checks.push(RuleCheck {
        rule: "one entrance to the goal",
        ok: entrances.len() == 1,
        detail: format!("{} entrances: {}", entrances.len(), entrances.join(", ")),
    });
    checks.push(posts_touch_walls(file));
    checks.extend(reachability(file));
    checks
}

/// Every post but the goal centre's touches a wall.
fn posts_touch_walls(file: &MazeFile) -> RuleCheck {
    let bare: Vec<String> = bare_posts(file)
        .iter()
        .take(5)
        .map(|(x, y)| format!("({x}, {y})"))
        .collect();
    let bare_count = bare_posts(file).len();
    RuleCheck {
        rule: "every post touches a wall",
        ok: bare_count == 0,
        detail: if bare_count == 0 {
            "all posts but the goal centre touch a wall".into()
        } else {
            format!(
                "{bare_count} bare posts (x, y from the bottom-left corner): {}",
                bare.join(", ")
            )
        },
    }
}

/// No cell is unreachable from the start, and the goal is reachable.
fn reachability(file: &MazeFile) -> [RuleCheck; 2] {
    let m = &file.maze;
    let mut start = CellSet::new();
    start.insert(file.start);
    let mut map = StepMap::new();
    map.flood(m, &start, Unknown::Wall, &CellSet::new());
    let unreachable: Vec<Cell> = m.cells().filter(|&c| map.get(c) == UNREACHABLE).collect();
    let goal_reachable = file.goals.iter().any(|g| map.get(g) != UNREACHABLE);
    [
        RuleCheck {
            rule: "no unreachable cell",
            ok: unreachable.is_empty(),
            detail: format!("{} unreachable cells", unreachable.len()),
        },
        RuleCheck {
            rule: "goal reachable",
            ok: goal_reachable,
            detail: if goal_reachable {
                "a path exists".into()
            } else {
                "no path from the start to the goal".into()
            },
        },
    ]
}

/// Interior posts touching no wall, except posts inside the goal area.
fn bare_posts(file: &MazeFile) -> Vec<(usize, usize)> {
    let m = &file.maze;
    let mut out = Vec::new();
    for py in 1..m.height() {
        for px in 1..m.width() {
            // The four cells around post (px, py): sw, se, nw, ne.
            let c = |x: usize, y: usize| Cell::new(x as u8, y as u8);
            let (sw, se, nw) = (c(px - 1, py - 1), c(px, py - 1), c(px - 1, py));
            let ne = c(px, py);
            if [sw, se, nw, ne].iter().all(|&g| file.goals.contains(g)) {
                continue;
            }
            let touches = m.side(sw, Dir::East) == Side::Wall
                || m.side(sw, Dir::North) == Side::Wall
                || m.side(ne, Dir::West) == Side::Wall
                || m.side(ne, Dir::South) == Side::Wall;
            if !touches {
                out.push((px, py));
            }
        }
    }
    out
}
