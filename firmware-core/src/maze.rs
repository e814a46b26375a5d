//! The maze model of thesis §3: cells, directions and the wall byte.
//!
//! Every cell keeps one byte. Its low nibble is the thesis' wall byte of
//! table 3.4 (bit 0 north, bit 1 east, bit 2 south, bit 3 west; **1 = no
//! wall**). Its high nibble, which the thesis leaves reserved, is the
//! known-wall mask (same bit order, 1 = this side has been seen), so that an
//! unknown side and a wall can be told apart. A maze of up to
//! [`MAX_SIDE`] × [`MAX_SIDE`] cells fits the same 1 KiB array: the classic
//! 16 × 16 and the half-size 32 × 32 contests use one code path.

/// The longest side a maze may have, in cells (the half-size contest).
pub const MAX_SIDE: usize = 32;
/// The number of cells the maze storage holds.
pub const MAX_CELLS: usize = MAX_SIDE * MAX_SIDE;

/// An absolute direction (thesis §3.3): 0 north (up), 1 east, 2 south, 3 west.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Dir {
    /// Up, towards larger y.
    North = 0,
    /// Right, towards larger x.
    East = 1,
    /// Down, towards smaller y.
    South = 2,
    /// Left, towards smaller x.
    West = 3,
}

/// A direction relative to the mouse's heading (table 3.1).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Rel {
    /// Straight on.
    Front = 0,
    /// A quarter turn clockwise.
    Right = 1,
    /// A half turn.
    Back = 2,
    /// A quarter turn anticlockwise.
    Left = 3,
}

impl Rel {
    /// The four relative directions in table order.
    pub const ALL: [Rel; 4] = [Rel::Front, Rel::Right, Rel::Back, Rel::Left];

    /// The relative direction with table index `i % 4`.
    pub const fn from_index(i: u8) -> Rel {
        Rel::ALL[(i % 4) as usize]
    }

    /// Quarter turns this direction costs the mouse (a half turn counts 2).
    pub const fn quarter_turns(self) -> u32 {
        match self {
            Rel::Front => 0,
            Rel::Right | Rel::Left => 1,
            Rel::Back => 2,
        }
    }
}

impl Dir {
    /// The four absolute directions in table order.
    pub const ALL: [Dir; 4] = [Dir::North, Dir::East, Dir::South, Dir::West];

    /// The direction with table index `i % 4`.
    pub const fn from_index(i: u8) -> Dir {
        Dir::ALL[(i % 4) as usize]
    }

    /// Relative → absolute (table 3.1): `(Dir + rel) % 4`.
    pub const fn turn(self, rel: Rel) -> Dir {
        Dir::from_index(self as u8 + rel as u8)
    }

    /// Absolute → relative (equation 3-2, table 3.2): `(dst + 4 − Dir) % 4`.
    pub const fn rel_to(self, dst: Dir) -> Rel {
        Rel::from_index(dst as u8 + 4 - self as u8)
    }

    /// The opposite direction.
    pub const fn opposite(self) -> Dir {
        self.turn(Rel::Back)
    }

    /// This side's bit in the wall byte (table 3.4).
    pub const fn bit(self) -> u8 {
        1 << self as u8
    }

    /// True for north and south.
    pub const fn is_vertical(self) -> bool {
        matches!(self, Dir::North | Dir::South)
    }
}

/// A cell (x, y); (0, 0) is bottom-left, x grows to the right, y upwards.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Cell {
    /// Column, from the left.
    pub x: u8,
    /// Row, from the bottom.
    pub y: u8,
}

impl Cell {
    /// The cell at column `x`, row `y`.
    pub const fn new(x: u8, y: u8) -> Cell {
        Cell { x, y }
    }

    /// The storage index of this cell (row-major on [`MAX_SIDE`] columns).
    pub const fn index(self) -> usize {
        self.y as usize * MAX_SIDE + self.x as usize
    }

    /// The cell with storage index `i`.
    pub const fn from_index(i: usize) -> Cell {
        Cell::new((i % MAX_SIDE) as u8, (i / MAX_SIDE) as u8)
    }

    /// Manhattan distance between two cells.
    pub const fn manhattan(self, other: Cell) -> u32 {
        self.x.abs_diff(other.x) as u32 + self.y.abs_diff(other.y) as u32
    }
}

/// The state of one side of a cell as the maze knows it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    /// Not yet seen.
    Unknown,
    /// Seen, no wall.
    Open,
    /// Seen, a wall.
    Wall,
}

/// A maze size outside 1..=[`MAX_SIDE`] on either axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SizeError {
    /// The requested width.
    pub width: usize,
    /// The requested height.
    pub height: usize,
}

/// The walls of a maze: what a mouse knows, or (all known) the real maze.
#[derive(Clone, PartialEq, Eq)]
pub struct Maze {
    width: u8,
    height: u8,
    cells: [u8; MAX_CELLS],
}

impl Maze {
    /// A maze of the given size whose outer walls are known and whose inner
    /// walls are all unknown.
    pub fn new(width: usize, height: usize) -> Result<Maze, SizeError> {
        if width == 0 || height == 0 || width > MAX_SIDE || height > MAX_SIDE {
            return Err(SizeError { width, height });
        }
        let mut maze = Maze {
            width: width as u8,
            height: height as u8,
            cells: [0; MAX_CELLS],
        };
        for x in 0..width as u8 {
            maze.set(Cell::new(x, 0), Dir::South, true);
            maze.set(Cell::new(x, height as u8 - 1), Dir::North, true);
        }
        for y in 0..height as u8 {
            maze.set(Cell::new(0, y), Dir::West, true);
            maze.set(Cell::new(width as u8 - 1, y), Dir::East, true);
        }
        Ok(maze)
    }

    /// Width in cells.
    pub fn width(&self) -> usize {
        self.width as usize
    }

    /// Height in cells.
    pub fn height(&self) -> usize {
        self.height as usize
    }

    /// Whether `cell` lies inside the maze.
    pub fn contains(&self, cell: Cell) -> bool {
        cell.x < self.width && cell.y < self.height
    }

    /// The neighbour across `dir` (table 3.3), if it is inside the maze.
    pub fn neighbour(&self, cell: Cell, dir: Dir) -> Option<Cell> {
        let (x, y) = (cell.x as i16, cell.y as i16);
        let (nx, ny) = match dir {
            Dir::North => (x, y + 1),
            Dir::East => (x + 1, y),
            Dir::South => (x, y - 1),
            Dir::West => (x - 1, y),
        };
        let next = Cell::new(nx as u8, ny as u8);
        (nx >= 0 && ny >= 0 && self.contains(next)).then_some(next)
    }

    /// The thesis' wall byte of `cell` (table 3.4): bit set = no wall, and
    /// unknown sides read as walls, exactly as the thesis' firmware stores it.
    pub fn wall_byte(&self, cell: Cell) -> u8 {
        self.cells[cell.index()] & 0x0f
    }

    /// The known-side mask of `cell`: bit set = that side has been seen.
    pub fn known_mask(&self, cell: Cell) -> u8 {
        self.cells[cell.index()] >> 4
    }

    /// What is known of the side `dir` of `cell`.
    pub fn side(&self, cell: Cell, dir: Dir) -> Side {
        let byte = self.cells[cell.index()];
        if byte & (dir.bit() << 4) == 0 {
            Side::Unknown
        } else if byte & dir.bit() != 0 {
            Side::Open
        } else {
            Side::Wall
        }
    }

    /// True when the side is known to be open.
    pub fn is_open(&self, cell: Cell, dir: Dir) -> bool {
        self.side(cell, dir) == Side::Open
    }

    /// True when every side of `cell` is known.
    pub fn is_fully_known(&self, cell: Cell) -> bool {
        self.known_mask(cell) == 0x0f
    }

    /// True when every side of every cell is known.
    pub fn is_complete(&self) -> bool {
        self.cells().all(|c| self.is_fully_known(c))
    }

    /// Records a wall (`true`) or an opening on side `dir` of `cell` and on
    /// the matching side of its neighbour. A later observation overrides an
    /// earlier one. The outer boundary stays a wall whatever is reported.
    /// Returns true when what the maze knew changed.
    pub fn set_wall(&mut self, cell: Cell, dir: Dir, wall: bool) -> bool {
        let Some(next) = self.neighbour(cell, dir) else {
            return false;
        };
        let before = self.side(cell, dir);
        self.set(cell, dir, wall);
        self.set(next, dir.opposite(), wall);
        before != self.side(cell, dir)
    }

    /// Forgets side `dir` of `cell` (and of its neighbour): it becomes unknown.
    pub fn forget_wall(&mut self, cell: Cell, dir: Dir) {
        if let Some(next) = self.neighbour(cell, dir) {
            self.cells[cell.index()] &= !(dir.bit() | dir.bit() << 4);
            let o = dir.opposite();
            self.cells[next.index()] &= !(o.bit() | o.bit() << 4);
        }
    }

    /// Number of open sides of `cell` known so far.
    pub fn open_sides(&self, cell: Cell) -> u32 {
        (self.wall_byte(cell) & self.known_mask(cell)).count_ones()
    }

    /// Every cell of the maze, row by row from the bottom.
    pub fn cells(&self) -> impl Iterator<Item = Cell> + '_ {
        (0..self.height).flat_map(move |y| (0..self.width).map(move |x| Cell::new(x, y)))
    }

    fn set(&mut self, cell: Cell, dir: Dir, wall: bool) {
        let byte = &mut self.cells[cell.index()];
        *byte |= dir.bit() << 4;
        if wall {
            *byte &= !dir.bit();
        } else {
            *byte |= dir.bit();
        }
    }
}

impl core::fmt::Debug for Maze {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "Maze {}x{}", self.width, self.height)
    }
}

/// A set of cells, one bit per cell; row y is word y, bit x is column x.
#[derive(Clone, Copy, PartialEq, Eq, Default)]
pub struct CellSet {
    rows: [u32; MAX_SIDE],
}

impl CellSet {
    /// The empty set.
    pub const fn new() -> CellSet {
        CellSet {
            rows: [0; MAX_SIDE],
        }
    }

    /// Adds `cell`.
    pub fn insert(&mut self, cell: Cell) {
        self.rows[cell.y as usize] |= 1 << cell.x;
    }

    /// Removes `cell`.
    pub fn remove(&mut self, cell: Cell) {
        self.rows[cell.y as usize] &= !(1 << cell.x);
    }

    /// Whether `cell` is in the set.
    pub fn contains(&self, cell: Cell) -> bool {
        self.rows[cell.y as usize] & (1 << cell.x) != 0
    }

    /// Whether the set is empty.
    pub fn is_empty(&self) -> bool {
        self.rows.iter().all(|&r| r == 0)
    }

    /// Number of cells in the set.
    pub fn len(&self) -> usize {
        self.rows.iter().map(|r| r.count_ones() as usize).sum()
    }

    /// The bits of row `y` (bit x = cell (x, y)).
    pub fn row(&self, y: usize) -> u32 {
        self.rows[y]
    }

    /// Replaces the bits of row `y`.
    pub fn set_row(&mut self, y: usize, bits: u32) {
        self.rows[y] = bits;
    }

    /// The cells of the set, row by row from the bottom.
    pub fn iter(&self) -> impl Iterator<Item = Cell> + '_ {
        self.rows.iter().enumerate().flat_map(|(y, &row)| {
            let mut bits = row;
            core::iter::from_fn(move || {
                if bits == 0 {
                    return None;
                }
                let x = bits.trailing_zeros();
                bits &= bits - 1;
                Some(Cell::new(x as u8, y as u8))
            })
        })
    }
}

impl core::fmt::Debug for CellSet {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_set().entries(self.iter()).finish()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn direction_tables_match_thesis() {
        // Table 3.1: relative → absolute.
        assert_eq!(Dir::East.turn(Rel::Right), Dir::South);
        assert_eq!(Dir::West.turn(Rel::Right), Dir::North);
        assert_eq!(Dir::North.turn(Rel::Left), Dir::West);
        assert_eq!(Dir::South.turn(Rel::Back), Dir::North);
        // Table 3.2: absolute → relative.
        for from in Dir::ALL {
            for rel in Rel::ALL {
                assert_eq!(from.rel_to(from.turn(rel)), rel);
            }
        }
        assert_eq!(Dir::North.rel_to(Dir::West), Rel::Left);
    }

    #[test]
    fn neighbours_follow_table_3_3_and_stop_at_the_edge() {
        let maze = Maze::new(16, 16).unwrap();
        let c = Cell::new(3, 5);
        assert_eq!(maze.neighbour(c, Dir::North), Some(Cell::new(3, 6)));
        assert_eq!(maze.neighbour(c, Dir::East), Some(Cell::new(4, 5)));
        assert_eq!(maze.neighbour(c, Dir::South), Some(Cell::new(3, 4)));
        assert_eq!(maze.neighbour(c, Dir::West), Some(Cell::new(2, 5)));
        assert_eq!(maze.neighbour(Cell::new(0, 0), Dir::West), None);
        assert_eq!(maze.neighbour(Cell::new(15, 15), Dir::North), None);
    }

    #[test]
    fn wall_byte_is_one_for_no_wall_and_shared_with_the_neighbour() {
        let mut maze = Maze::new(4, 4).unwrap();
        let c = Cell::new(1, 1);
        assert_eq!(maze.wall_byte(c), 0, "all zero at start (table 3.4)");
        assert_eq!(maze.side(c, Dir::North), Side::Unknown);
        assert!(maze.set_wall(c, Dir::North, false));
        assert!(maze.set_wall(c, Dir::East, true));
        assert_eq!(maze.wall_byte(c), 0b0001);
        assert_eq!(maze.known_mask(c), 0b0011);
        assert_eq!(maze.side(Cell::new(1, 2), Dir::South), Side::Open);
        assert_eq!(maze.side(Cell::new(2, 1), Dir::West), Side::Wall);
        assert!(!maze.set_wall(c, Dir::East, true), "no change");
        assert!(maze.set_wall(c, Dir::East, false), "a later sighting wins");
        // The boundary cannot be opened.
        assert!(!maze.set_wall(Cell::new(0, 0), Dir::West, false));
        assert_eq!(maze.side(Cell::new(0, 0), Dir::West), Side::Wall);
    }

    #[test]
    fn sizes_up_to_32_share_one_layout() {
        assert!(Maze::new(32, 32).is_ok());
        assert!(Maze::new(33, 16).is_err());
        assert!(Maze::new(0, 4).is_err());
        let maze = Maze::new(32, 32).unwrap();
        assert_eq!(maze.cells().count(), 1024);
    }

    #[test]
    fn cell_set_iterates_what_was_inserted() {
        let mut set = CellSet::new();
        set.insert(Cell::new(31, 31));
        set.insert(Cell::new(0, 0));
        set.insert(Cell::new(5, 2));
        assert_eq!(set.len(), 3);
        let cells: [Cell; 3] = {
            let mut it = set.iter();
            [it.next().unwrap(), it.next().unwrap(), it.next().unwrap()]
        };
        assert_eq!(cells, [Cell::new(0, 0), Cell::new(5, 2), Cell::new(31, 31)]);
        set.remove(Cell::new(5, 2));
        assert!(!set.contains(Cell::new(5, 2)));
    }
}
