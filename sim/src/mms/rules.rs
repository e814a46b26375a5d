//! mms's rules of motion on the grid (`src/Window.cpp` of mackorone/mms:
//! `isWall`, `moveForward`, `turn`): the mouse stands on half-step
//! positions (a cell's centre, or the middle of one of its sides) and
//! heads in eighths of a turn; a wall query looks along that heading for
//! a given number of half-steps; a move goes as far as the walls allow.
//! The start is cell (0, 0) facing north, the goal the maze's centre.

use firmware_core::{Cell, Dir, Maze, Side};

use super::protocol::{Look, Turn};
use super::stats::Stats;

/// The walls a mouse is answered from.
pub trait WallSource {
    /// Width and height in cells.
    fn size(&self) -> (i32, i32);
    /// Whether the `dir` side of cell (x, y), inside the maze, is a wall.
    fn wall(&self, x: i32, y: i32, dir: Dir) -> bool;
}

/// The true maze: every side must be known.
pub struct TrueWalls<'m>(pub &'m Maze);

impl WallSource for TrueWalls<'_> {
    fn size(&self) -> (i32, i32) {
        (self.0.width() as i32, self.0.height() as i32)
    }
    fn wall(&self, x: i32, y: i32, dir: Dir) -> bool {
        self.0.side(Cell::new(x as u8, y as u8), dir) != Side::Open
    }
}

/// A mouse's own map as the firmware read it: a side not yet seen is open.
pub struct SeenWalls<'m>(pub &'m Maze);

impl WallSource for SeenWalls<'_> {
    fn size(&self) -> (i32, i32) {
        (self.0.width() as i32, self.0.height() as i32)
    }
    fn wall(&self, x: i32, y: i32, dir: Dir) -> bool {
        self.0.side(Cell::new(x as u8, y as u8), dir) == Side::Wall
    }
}

/// Where the mouse stands: half-step coordinates (a cell's centre is
/// odd, odd) and its heading in eighths of a turn clockwise from north.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Pose {
    /// Half-steps from the maze's west edge.
    pub x: i32,
    /// Half-steps from the maze's south edge.
    pub y: i32,
    /// Eighths of a turn clockwise from north (0..8).
    pub eighths: u8,
}

impl Pose {
    /// mms's start: cell (0, 0)'s centre, facing north.
    pub const START: Pose = Pose {
        x: 1,
        y: 1,
        eighths: 0,
    };

    /// The cell mms says the mouse is in (on a side, the one east or
    /// north of it).
    pub fn cell(self) -> (i32, i32) {
        (self.x / 2, self.y / 2)
    }

    /// Whether the mouse stands at a cell's centre facing along the grid.
    pub fn is_square(self) -> bool {
        self.x % 2 == 1 && self.y % 2 == 1 && self.eighths.is_multiple_of(2)
    }

    /// The heading as a grid direction, when it is one.
    pub fn dir(self) -> Option<Dir> {
        self.eighths
            .is_multiple_of(2)
            .then(|| Dir::from_index(self.eighths / 2))
    }

    /// One half-step on along `eighths`.
    fn step(self, eighths: u8) -> Pose {
        let (dx, dy) = [
            (0, 1),
            (1, 1),
            (1, 0),
            (1, -1),
            (0, -1),
            (-1, -1),
            (-1, 0),
            (-1, 1),
        ][eighths as usize % 8];
        Pose {
            x: self.x + dx,
            y: self.y + dy,
            ..self
        }
    }
}

/// The goal cells: the maze's centre (one, two or four cells), as mms
/// places it.
pub fn in_centre(cell: (i32, i32), (w, h): (i32, i32)) -> bool {
    let xs = [(w - 1) / 2, w / 2];
    let ys = [(h - 1) / 2, h / 2];
    xs.contains(&cell.0) && ys.contains(&cell.1)
}

/// mms's `isWall(semiPos, semiDir)`: whether a wall (or a post) is
/// directly ahead of a mouse at `p` looking along `e` eighths.
fn blocked(walls: &dyn WallSource, p: Pose, e: u8) -> bool {
    let (w, h) = walls.size();
    if p.x < 0 || p.y < 0 || p.x > 2 * w || p.y > 2 * h {
        return true;
    }
    let (cx, cy) = (p.x / 2, p.y / 2);
    let cardinal = |e: u8| Dir::from_index(e / 2);
    match (p.x % 2 == 1, p.y % 2 == 1) {
        // A corner post.
        (false, false) => true,
        // A cell's centre: a diagonal looks at a corner.
        (true, true) => e % 2 == 1 || walls.wall(cx, cy, cardinal(e)),
        // On a west–east side between two cells (x even).
        (false, true) => match e {
            0 | 4 => true,
            2 | 6 => false,
            1 => p.x != 2 * w && walls.wall(cx, cy, Dir::North),
            3 => p.x != 2 * w && walls.wall(cx, cy, Dir::South),
            7 => p.x != 0 && walls.wall(cx - 1, cy, Dir::North),
            _ => p.x != 0 && walls.wall(cx - 1, cy, Dir::South),
        },
        // On a south–north side between two cells (y even).
        (true, false) => match e {
            2 | 6 => true,
            0 | 4 => false,
            1 => p.y != 2 * h && walls.wall(cx, cy, Dir::East),
            7 => p.y != 2 * h && walls.wall(cx, cy, Dir::West),
            3 => p.y != 0 && walls.wall(cx, cy - 1, Dir::East),
            _ => p.y != 0 && walls.wall(cx, cy - 1, Dir::West),
        },
    }
}

/// mms's `isWall(semiPos, semiDir, halfStepsAhead)`: a wall anywhere
/// from `p` to `ahead` half-steps on along `e`.
pub fn wall_within(walls: &dyn WallSource, mut p: Pose, e: u8, ahead: i32) -> bool {
    if blocked(walls, p, e) {
        return true;
    }
    for _ in 0..ahead.max(0) {
        p = p.step(e);
        if blocked(walls, p, e) {
            return true;
        }
    }
    false
}

/// A mouse under mms's rules: where it is and what mms has counted.
#[derive(Clone, Debug)]
pub struct Rules {
    /// Where it stands.
    pub pose: Pose,
    /// mms's statistics.
    pub stats: Stats,
    /// Turns made (45° and 90° alike, as mms counts them).
    pub turns: u32,
    /// Half-steps driven.
    pub half_steps: u32,
    /// Moves that crashed.
    pub crashes: u32,
    /// Every half-step position stood on, in order.
    pub trail: Vec<(i32, i32)>,
}

impl Default for Rules {
    fn default() -> Self {
        Rules::new()
    }
}

impl Rules {
    /// A mouse at the start, nothing counted.
    pub fn new() -> Rules {
        Rules {
            pose: Pose::START,
            stats: Stats::new(),
            turns: 0,
            half_steps: 0,
            crashes: 0,
            trail: vec![(Pose::START.x, Pose::START.y)],
        }
    }

    /// `wallFront N` and the like.
    pub fn wall(&self, walls: &dyn WallSource, look: Look, half_steps: i32) -> bool {
        let e = (self.pose.eighths + look.eighths()) % 8;
        wall_within(walls, self.pose, e, half_steps - 1)
    }

    /// How far a move of `half_steps` gets before a wall: 0 when it cannot
    /// start (fewer than 1 asked for, or a wall directly ahead).
    pub fn reach(&self, walls: &dyn WallSource, half_steps: i32) -> i32 {
        let e = self.pose.eighths;
        if half_steps < 1 || wall_within(walls, self.pose, e, 0) {
            return 0;
        }
        let mut allowed = 1;
        while allowed < half_steps && !wall_within(walls, self.pose, e, allowed) {
            allowed += 1;
        }
        allowed
    }

    /// A move of `half_steps` begins (mms counts the distance asked for).
    pub fn move_begins(&mut self, half_steps: i32) {
        self.stats.moved(half_steps, self.pose.cell() == (0, 0));
    }

    /// One half-step of a move driven.
    pub fn half_step(&mut self) {
        self.pose = self.pose.step(self.pose.eighths);
        self.half_steps += 1;
        self.trail.push((self.pose.x, self.pose.y));
    }

    /// A move has ended where the mouse stands (`crashed` short of where
    /// it was asked to go).
    pub fn move_ends(&mut self, size: (i32, i32), crashed: bool) {
        self.crashes += crashed as u32;
        self.movement_ended(size);
    }

    /// `moveForward`/`moveForwardHalf` on `walls`, driven at once: true
    /// for `ack`, false for `crash` (after going as far as it could).
    pub fn forward(&mut self, walls: &dyn WallSource, half_steps: i32) -> bool {
        let reach = self.reach(walls, half_steps);
        if reach == 0 {
            self.crashes += 1;
            return false;
        }
        self.move_begins(half_steps);
        for _ in 0..reach {
            self.half_step();
        }
        self.move_ends(walls.size(), reach != half_steps);
        reach == half_steps
    }

    /// A turn.
    pub fn turn(&mut self, size: (i32, i32), turn: Turn) {
        self.pose.eighths = (self.pose.eighths as i8 + turn.eighths()).rem_euclid(8) as u8;
        self.turns += 1;
        self.stats.turned();
        self.movement_ended(size);
    }

    /// `ackReset`: back at the start, the next run penalised.
    pub fn ack_reset(&mut self) {
        self.pose = Pose::START;
        self.trail.push((Pose::START.x, Pose::START.y));
        self.stats.reset();
    }

    fn movement_ended(&mut self, size: (i32, i32)) {
        let cell = self.pose.cell();
        self.stats
            .movement_ended(in_centre(cell, size), cell == (0, 0));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mms::protocol::Stat;

    /// A 2 × 2 maze: (0, 0) open north to (0, 1), which is open east to
    /// (1, 1), which is open south to (1, 0); a wall between (0, 0) and
    /// (1, 0).
    fn u_maze() -> Maze {
        let mut m = Maze::new(2, 2).unwrap();
        for c in m.cells().collect::<Vec<_>>() {
            for d in Dir::ALL {
                m.set_wall(c, d, true);
            }
        }
        m.set_wall(Cell::new(0, 0), Dir::North, false);
        m.set_wall(Cell::new(0, 1), Dir::East, false);
        m.set_wall(Cell::new(1, 1), Dir::South, false);
        m
    }

    #[test]
    fn queries_and_moves_follow_mms_on_half_steps() {
        let m = u_maze();
        let walls = TrueWalls(&m);
        let mut r = Rules::new();
        assert!(!r.wall(&walls, Look::Front, 1));
        assert!(r.wall(&walls, Look::Right, 1));
        // Two cells ahead is (0, 1)'s north wall: wallFront 3 sees it.
        assert!(!r.wall(&walls, Look::Front, 2));
        assert!(r.wall(&walls, Look::Front, 3));
        // A diagonal from a cell's centre looks at a corner.
        assert!(r.wall(&walls, Look::FrontRight, 1));
        // moveForward 2 gets one cell, then crashes.
        assert!(!r.forward(&walls, 4));
        assert_eq!(
            r.pose,
            Pose {
                x: 1,
                y: 3,
                eighths: 0
            }
        );
        assert_eq!(r.stats.reply(Stat::TotalDistance), "4");
        r.turn(walls.size(), Turn::Right90);
        // Every cell of a 2 × 2 maze is its centre: the run is finished.
        assert!(r.stats.solved());
        // From the middle of a side a diagonal looks across the cell.
        r.forward(&walls, 1);
        assert_eq!(
            r.pose,
            Pose {
                x: 2,
                y: 3,
                eighths: 2
            }
        );
        r.turn(walls.size(), Turn::Right45);
        assert!(
            !r.wall(&walls, Look::Front, 1),
            "(1, 1)'s south side is open"
        );
        assert!(r.forward(&walls, 1));
        assert_eq!(
            r.pose,
            Pose {
                x: 3,
                y: 2,
                eighths: 3
            }
        );
    }

    #[test]
    fn the_centre_is_one_two_or_four_cells() {
        assert!(in_centre((7, 8), (16, 16)));
        assert!(!in_centre((6, 8), (16, 16)));
        assert!(in_centre((2, 2), (5, 5)));
        assert!(!in_centre((3, 2), (5, 5)));
        assert!(in_centre((3, 2), (6, 5)));
    }
}
