//! A generator of legal classic mazes from a seed: the project's own mazes.

use firmware_core::{Cell, CellSet, Dir, Maze, Side};
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::mazefile::{MazeFile, centre};

/// A legal maze of `width` × `height` cells (each 2..=32) from `seed`: a
/// random depth-first spanning tree (every cell reachable, every post
/// touched), the start in the bottom-left corner with three walls, the
/// centre goal area with one entrance, then `loops` extra openings that keep
/// every post touching a wall. The same arguments give the same maze.
pub fn generate(width: usize, height: usize, seed: u64, loops: usize) -> Result<MazeFile, String> {
    if !(2..=32).contains(&width) || !(2..=32).contains(&height) {
        return Err(format!(
            "a maze from 2 × 2 to 32 × 32 cells, not {width} × {height}"
        ));
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let goals = centre(width, height);
    let start = Cell::new(0, 0);
    let mut maze = walled(width, height, &goals)?;
    carve(&mut maze, &mut rng, &goals, start);
    // One entrance to the goal area.
    let mut doors: Vec<(Cell, Dir)> = goals
        .iter()
        .flat_map(|g| Dir::ALL.map(move |d| (g, d)))
        .filter(|&(g, d)| {
            maze.neighbour(g, d)
                .is_some_and(|n| !goals.contains(n) && n != start)
        })
        .collect();
    doors.sort();
    let (g, d) = doors[rng.random_range(0..doors.len())];
    maze.set_wall(g, d, false);
    open_loops(&mut maze, &mut rng, &goals, start, loops);
    Ok(MazeFile {
        name: format!("generated-{width}x{height}-seed{seed}"),
        maze,
        start,
        goals,
        enclosed: true,
    })
}

/// Every wall up, but inside the goal area.
fn walled(width: usize, height: usize, goals: &CellSet) -> Result<Maze, String> {
    let mut maze = Maze::new(width, height).map_err(|e| format!("{e:?}"))?;
    for c in maze.cells().collect::<Vec<_>>() {
        for d in Dir::ALL {
            maze.set_wall(c, d, true);
        }
    }
    for g in goals.iter() {
        for d in Dir::ALL {
            if maze.neighbour(g, d).is_some_and(|n| goals.contains(n)) {
                maze.set_wall(g, d, false);
            }
        }
    }
    Ok(maze)
}

/// Depth-first carving over the cells outside the goal area; the start
/// joins the tree by its north side only, so it keeps three walls.
fn carve(maze: &mut Maze, rng: &mut ChaCha8Rng, goals: &CellSet, start: Cell) {
    let mut visited = *goals;
    visited.insert(start);
    let first = Cell::new(0, 1);
    maze.set_wall(start, Dir::North, false);
    visited.insert(first);
    let mut stack = vec![first];
    while let Some(&cell) = stack.last() {
        let mut options: Vec<Dir> = Dir::ALL
            .into_iter()
            .filter(|&d| {
                maze.neighbour(cell, d)
                    .is_some_and(|n| !visited.contains(n))
            })
            .collect();
        if options.is_empty() {
            stack.pop();
            continue;
        }
        options.shuffle(rng);
        let d = options[0];
        let next = maze.neighbour(cell, d).expect("filtered above");
        maze.set_wall(cell, d, false);
        visited.insert(next);
        stack.push(next);
    }
}

/// Opens `loops` interior walls whose two end posts keep another wall
/// (so that every post still touches a wall), away from the goal area and
/// the start.
fn open_loops(maze: &mut Maze, rng: &mut ChaCha8Rng, goals: &CellSet, start: Cell, loops: usize) {
    let (width, height) = (maze.width(), maze.height());
    let mut opened = 0;
    let mut tries = 0;
    while opened < loops && tries < loops * 100 {
        tries += 1;
        let cell = Cell::new(
            rng.random_range(0..width) as u8,
            rng.random_range(0..height) as u8,
        );
        let d = if rng.random_bool(0.5) {
            Dir::North
        } else {
            Dir::East
        };
        let Some(next) = maze.neighbour(cell, d) else {
            continue;
        };
        let touches_goal = goals.contains(cell) || goals.contains(next);
        if touches_goal || cell == start || next == start || maze.side(cell, d) != Side::Wall {
            continue;
        }
        maze.set_wall(cell, d, false);
        if ends_keep_a_wall(maze, cell, d, goals) {
            opened += 1;
        } else {
            maze.set_wall(cell, d, true);
        }
    }
}

/// Whether both posts at the ends of the side `d` of `cell` still touch a
/// wall (posts inside the goal area excepted).
fn ends_keep_a_wall(maze: &Maze, cell: Cell, d: Dir, goals: &CellSet) -> bool {
    // Posts are named by their north-east cell (px, py) = lattice point.
    let (x, y) = (cell.x as usize, cell.y as usize);
    let posts = match d {
        Dir::North => [(x, y + 1), (x + 1, y + 1)],
        _ => [(x + 1, y), (x + 1, y + 1)],
    };
    posts.iter().all(|&(px, py)| {
        if px == 0 || py == 0 || px == maze.width() || py == maze.height() {
            return true;
        }
        let c = |x: usize, y: usize| Cell::new(x as u8, y as u8);
        let (sw, ne) = (c(px - 1, py - 1), c(px, py));
        let around = [sw, c(px, py - 1), c(px - 1, py), ne];
        around.iter().all(|&g| goals.contains(g))
            || maze.side(sw, Dir::East) == Side::Wall
            || maze.side(sw, Dir::North) == Side::Wall
            || maze.side(ne, Dir::West) == Side::Wall
            || maze.side(ne, Dir::South) == Side::Wall
    })
}
