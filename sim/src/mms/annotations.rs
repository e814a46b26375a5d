//! A mouse's own view of the maze: the walls, colours and texts it set on
//! the cells with `setWall`, `setColor` and `setText` (mms shows them on
//! the maze; the host logs and draws them).

use std::collections::{BTreeMap, BTreeSet};

use super::protocol::Command;

/// The cell annotations a mouse has made, as mms keeps them: commands
/// about cells outside the maze are ignored.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Annotations {
    /// Colour character (see [`super::protocol::COLORS`]) by cell.
    pub colors: BTreeMap<(i32, i32), char>,
    /// Text by cell.
    pub texts: BTreeMap<(i32, i32), String>,
    /// Walls set, each side once: (x, y, 'n' or 'e'), or 's'/'w' on the
    /// maze's south and west edges.
    pub walls: BTreeSet<(i32, i32, char)>,
    /// Annotation commands applied (a log writes them when it changes).
    pub version: u64,
}

impl Annotations {
    /// Applies an annotation command in a `width` × `height` maze; false
    /// for any other command.
    pub fn apply(&mut self, cmd: &Command, (width, height): (i32, i32)) -> bool {
        let inside = |x: i32, y: i32| (0..width).contains(&x) && (0..height).contains(&y);
        match cmd {
            Command::MarkWall { x, y, dir, set } => {
                if inside(*x, *y) {
                    let side = canonical(*x, *y, *dir);
                    if *set {
                        self.walls.insert(side);
                    } else {
                        self.walls.remove(&side);
                    }
                }
            }
            Command::SetColor { x, y, color } => {
                if inside(*x, *y) {
                    self.colors.insert((*x, *y), *color);
                }
            }
            Command::ClearColor { x, y } => {
                self.colors.remove(&(*x, *y));
            }
            Command::ClearAllColor => self.colors.clear(),
            Command::SetText { x, y, text } => {
                if inside(*x, *y) {
                    self.texts.insert((*x, *y), text.clone());
                }
            }
            Command::ClearText { x, y } => {
                self.texts.remove(&(*x, *y));
            }
            Command::ClearAllText => self.texts.clear(),
            _ => return false,
        }
        self.version += 1;
        true
    }

    /// The walls set, as (cell, side) with the side a grid direction.
    pub fn wall_sides(&self) -> impl Iterator<Item = ((i32, i32), firmware_core::Dir)> + '_ {
        use firmware_core::Dir;
        self.walls.iter().map(|&(x, y, d)| {
            let dir = match d {
                'n' => Dir::North,
                'e' => Dir::East,
                's' => Dir::South,
                _ => Dir::West,
            };
            ((x, y), dir)
        })
    }
}

/// The walls a mouse set, as segments on the maze (m), for the logs and
/// the picture.
pub fn mouse_wall_segments(notes: &Annotations) -> Vec<[(f64, f64); 2]> {
    use crate::physics::world::CELL_M;
    use firmware_core::Dir;
    notes
        .wall_sides()
        .map(|((x, y), d)| {
            let (x0, y0) = (x as f64 * CELL_M, y as f64 * CELL_M);
            let (x1, y1) = (x0 + CELL_M, y0 + CELL_M);
            match d {
                Dir::North => [(x0, y1), (x1, y1)],
                Dir::East => [(x1, y0), (x1, y1)],
                Dir::South => [(x0, y0), (x1, y0)],
                Dir::West => [(x0, y0), (x0, y1)],
            }
        })
        .collect()
}

/// One name for each wall: a south or west side is its neighbour's
/// north or east one (except on the maze's edge).
fn canonical(x: i32, y: i32, dir: char) -> (i32, i32, char) {
    match dir {
        's' if y > 0 => (x, y - 1, 'n'),
        'w' if x > 0 => (x - 1, y, 'e'),
        d => (x, y, d),
    }
}

/// The colour of a colour character, as RGB (mms's palette).
pub fn rgb(color: char) -> [u8; 3] {
    match color {
        'k' => [0, 0, 0],
        'b' => [0, 0, 255],
        'a' => [128, 128, 128],
        'c' => [0, 255, 255],
        'g' => [0, 255, 0],
        'o' => [255, 165, 0],
        'r' => [255, 0, 0],
        'w' => [255, 255, 255],
        'y' => [255, 255, 0],
        'B' => [0, 0, 139],
        'C' => [0, 139, 139],
        'A' => [64, 64, 64],
        'G' => [0, 100, 0],
        'R' => [139, 0, 0],
        _ => [139, 139, 0],
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mms::protocol::{Parsed, parse};

    fn apply(a: &mut Annotations, line: &str) {
        let Parsed::Command(c) = parse(line) else {
            panic!("{line}")
        };
        assert!(a.apply(&c, (4, 4)));
    }

    #[test]
    fn a_wall_set_from_either_side_is_one_wall_and_outside_cells_are_ignored() {
        let mut a = Annotations::default();
        apply(&mut a, "setWall 1 1 s");
        apply(&mut a, "setWall 1 0 n");
        apply(&mut a, "setWall 0 0 w");
        apply(&mut a, "setWall 9 9 n");
        assert_eq!(a.walls.len(), 2);
        apply(&mut a, "clearWall 1 0 N");
        assert_eq!(a.walls.len(), 1);
        apply(&mut a, "setColor 2 2 G");
        apply(&mut a, "setColor -1 2 G");
        apply(&mut a, "setText 3 3 12");
        assert_eq!(a.colors.len(), 1);
        apply(&mut a, "clearAllColor");
        assert!(a.colors.is_empty());
        assert_eq!(a.texts[&(3, 3)], "12");
    }
}
