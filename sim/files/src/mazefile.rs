//! Maze files: micromouseonline/mazefiles text (`o` posts), kerikun11
//! `.maze` (`+` posts, `.` for an unknown wall), mms `.map` and `.num`.
//!
//! Every reader reports malformed input as a [`ParseError`] naming the
//! file, line, column and what was expected; none panics.

use std::fmt;
use std::path::Path;

use firmware_core::{Cell, CellSet, Dir, MAX_SIDE, Maze, SearchConfig, Side, Strategy};

/// A maze read from a file: the walls, the start and the goal.
#[derive(Clone, Debug)]
pub struct MazeFile {
    /// Where the maze came from (a path, or a name for generated mazes).
    pub name: String,
    /// The walls (unknown only where a kerikun file says `.`).
    pub maze: Maze,
    /// The start cell (`S`, else (0, 0)).
    pub start: Cell,
    /// The goal cells (`G`, else the centre cells); never the start.
    pub goals: CellSet,
    /// False when the file leaves a gap in the outer wall (the model closes it).
    pub enclosed: bool,
}

impl MazeFile {
    /// The heading out of the start cell: its one open side, else north.
    pub fn start_heading(&self) -> Dir {
        let open: Vec<Dir> = Dir::ALL
            .into_iter()
            .filter(|&d| self.maze.is_open(self.start, d))
            .collect();
        match open.as_slice() {
            [only] => *only,
            _ => Dir::North,
        }
    }

    /// The firmware's search configuration for this maze: its size, start,
    /// start heading and goals, `strategy`, and at most `trips` trips from
    /// the start to the goal.
    pub fn search_config(&self, strategy: Strategy, trips: u8) -> SearchConfig {
        SearchConfig {
            width: self.maze.width(),
            height: self.maze.height(),
            start: self.start,
            heading: self.start_heading(),
            goals: self.goals,
            strategy,
            trips,
        }
    }
}

/// The file formats the twin reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// micromouseonline/mazefiles text: `o` posts, `---` and `|` walls.
    Mazefiles,
    /// kerikun11 `.maze`: `+` posts, `.` for an unknown wall.
    Kerikun,
    /// mms `.map`: any character but a space is a wall.
    Map,
    /// mms `.num`: one line `X Y N E S W` per cell, 1 = wall.
    Num,
}

impl std::str::FromStr for Format {
    type Err = String;

    /// The format's name: `mazefiles`, `kerikun`, `map` or `num`.
    fn from_str(name: &str) -> Result<Format, String> {
        match name {
            "mazefiles" => Ok(Format::Mazefiles),
            "kerikun" => Ok(Format::Kerikun),
            "map" => Ok(Format::Map),
            "num" => Ok(Format::Num),
            _ => Err(format!("`{name}`: expected mazefiles, kerikun, map or num")),
        }
    }
}

impl Format {
    /// The format a file name implies: `.txt`, `.maze`, `.map`, `.num`.
    pub fn from_path(path: &Path) -> Option<Format> {
        match path.extension()?.to_str()? {
            "txt" => Some(Format::Mazefiles),
            "maze" => Some(Format::Kerikun),
            "map" => Some(Format::Map),
            "num" => Some(Format::Num),
            _ => None,
        }
    }
}

/// Malformed maze input: where, and what was expected there.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub struct ParseError {
    /// The file (or name) read.
    pub file: String,
    /// Line, from 1 (0 when the problem is the file as a whole).
    pub line: usize,
    /// Column, from 1 (0 when the problem is the line as a whole).
    pub column: usize,
    /// What the reader expected to find.
    pub expected: String,
}

impl fmt::Display for ParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // A problem of the file (or line) as a whole names no line (column).
        match (self.line, self.column) {
            (0, _) => write!(f, "{}: expected {}", self.file, self.expected),
            (line, 0) => write!(f, "{}:{line}: expected {}", self.file, self.expected),
            (line, column) => write!(
                f,
                "{}:{line}:{column}: expected {}",
                self.file, self.expected
            ),
        }
    }
}

/// Why a maze file could not be read.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    /// The file could not be opened or read.
    #[error("{file}: {cause}")]
    Io {
        /// The path.
        file: String,
        /// The cause (shown in the message, not chained: said once).
        cause: std::io::Error,
    },
    /// The file was read but is not a maze of its format.
    #[error(transparent)]
    Parse(#[from] ParseError),
}

/// Reads a maze file, its format taken from the extension (else sniffed).
pub fn read(path: &Path) -> Result<MazeFile, ReadError> {
    let file = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|cause| ReadError::Io {
        file: file.clone(),
        cause,
    })?;
    let text = String::from_utf8_lossy(&bytes);
    let format = Format::from_path(path).unwrap_or_else(|| sniff(&text));
    Ok(parse(&text, &file, format)?)
}

/// Guesses the format from the first character of the text.
pub fn sniff(text: &str) -> Format {
    match text.trim_start().chars().next() {
        Some('+') => Format::Kerikun,
        Some(c) if c.is_ascii_digit() => Format::Num,
        _ => Format::Mazefiles,
    }
}

/// Parses maze text of the given format; `file` names it in errors.
pub fn parse(text: &str, file: &str, format: Format) -> Result<MazeFile, ParseError> {
    match format {
        Format::Num => parse_num(text, file),
        _ => parse_grid(text, file, format),
    }
}

fn err(file: &str, line: usize, column: usize, expected: impl Into<String>) -> ParseError {
    ParseError {
        file: file.to_string(),
        line,
        column,
        expected: expected.into(),
    }
}

/// The centre cells of a maze: 2 × 2 for even sides, fewer for odd.
pub fn centre(width: usize, height: usize) -> CellSet {
    let mut set = CellSet::new();
    let xs = if width.is_multiple_of(2) {
        width / 2 - 1..=width / 2
    } else {
        width / 2..=width / 2
    };
    let ys = if height.is_multiple_of(2) {
        height / 2 - 1..=height / 2
    } else {
        height / 2..=height / 2
    };
    for x in xs {
        for y in ys.clone() {
            set.insert(Cell::new(x as u8, y as u8));
        }
    }
    set
}

/// The rows of a drawing (the blank lines around it dropped), where they
/// start in the file, and the maze size they draw.
struct Drawing<'t> {
    lines: Vec<&'t str>,
    first: usize,
    width: usize,
    height: usize,
}

/// The drawing in `text`, its size checked: 4 × width + 1 columns,
/// 2 × height + 1 rows, ASCII only, at most [`MAX_SIDE`] a side.
fn drawing<'t>(text: &'t str, file: &str) -> Result<Drawing<'t>, ParseError> {
    let lines: Vec<&str> = text.lines().collect();
    let last = lines
        .iter()
        .rposition(|l| !l.trim().is_empty())
        .map_or(0, |i| i + 1);
    let lines = &lines[..last];
    let first = lines
        .iter()
        .position(|l| !l.trim().is_empty())
        .unwrap_or(lines.len());
    if first == lines.len() {
        return Err(err(file, 1, 1, "a maze drawing (the file is empty)"));
    }
    let lines = &lines[first..];
    let line_no = |i: usize| first + i + 1;
    for (i, line) in lines.iter().enumerate() {
        if let Some((col, _)) = line.char_indices().find(|(_, c)| !c.is_ascii()) {
            let column = line[..col].chars().count() + 1;
            return Err(err(file, line_no(i), column, "an ASCII maze character"));
        }
    }
    let top = lines[0].trim_end();
    if top.len() < 5 || !(top.len() - 1).is_multiple_of(4) {
        return Err(err(
            file,
            line_no(0),
            top.len() + 1,
            "a top row of posts and walls 4 × width + 1 characters long",
        ));
    }
    let width = (top.len() - 1) / 4;
    if lines.len() < 3 || lines.len().is_multiple_of(2) {
        return Err(err(
            file,
            line_no(lines.len()),
            1,
            format!(
                "a post row after {} lines (2 × height + 1 lines in all)",
                lines.len()
            ),
        ));
    }
    let height = (lines.len() - 1) / 2;
    if width > MAX_SIDE || height > MAX_SIDE {
        return Err(err(
            file,
            line_no(0),
            1,
            format!("a maze of at most {MAX_SIDE} × {MAX_SIDE} cells, found {width} × {height}"),
        ));
    }
    Ok(Drawing {
        lines: lines.to_vec(),
        first,
        width,
        height,
    })
}

/// A drawing read row by row into a maze.
struct GridReader<'f> {
    file: &'f str,
    format: Format,
    width: usize,
    height: usize,
    maze: Maze,
    start: Option<Cell>,
    goals: CellSet,
    /// Where each 'G' is: a goal may not be the start cell.
    marks: Vec<(Cell, usize, usize)>,
    enclosed: bool,
}

fn parse_grid(text: &str, file: &str, format: Format) -> Result<MazeFile, ParseError> {
    let d = drawing(text, file)?;
    let mut r = GridReader {
        file,
        format,
        width: d.width,
        height: d.height,
        maze: Maze::new(d.width, d.height).expect("size checked above"),
        start: None,
        goals: CellSet::new(),
        marks: Vec::new(),
        enclosed: true,
    };
    for (i, raw) in d.lines.iter().enumerate() {
        let line = d.first + i + 1;
        let chars = r.row(raw, line)?;
        // Row i from the top: even rows are posts, odd rows cells.
        if i % 2 == 0 {
            // The wall row with cell row `height − i/2` to the north of it.
            r.post_row(line, d.height - i / 2, &chars)?;
        } else {
            r.cell_row(line, d.height - 1 - i / 2, &chars)?;
        }
    }
    r.finish()
}

impl GridReader<'_> {
    /// The characters of row `raw` (file line `line`), padded with spaces
    /// to the maze's width.
    fn row(&self, raw: &str, line: usize) -> Result<Vec<char>, ParseError> {
        let row = raw.trim_end();
        let expect_len = 4 * self.width + 1;
        if row.len() > expect_len {
            return Err(err(
                self.file,
                line,
                expect_len + 1,
                "the end of the line (the maze is narrower)",
            ));
        }
        Ok(row
            .chars()
            .chain(std::iter::repeat(' '))
            .take(expect_len)
            .collect())
    }

    /// A row of posts and horizontal walls: the south sides of cell row
    /// `y_above` (none at the outer edges).
    fn post_row(&mut self, line: usize, y_above: usize, chars: &[char]) -> Result<(), ParseError> {
        let format = self.format;
        for x in 0..=self.width {
            let c = chars[4 * x];
            let ok = match format {
                Format::Map => c != ' ',
                Format::Mazefiles => c == 'o',
                _ => c == '+' || c == 'o',
            };
            if !ok {
                let post = match format {
                    Format::Mazefiles => "a post 'o'",
                    _ => "a post '+'",
                };
                return Err(err(self.file, line, 4 * x + 1, post));
            }
        }
        for x in 0..self.width {
            let seg = &chars[4 * x + 1..4 * x + 4];
            let side = match (format, seg) {
                (Format::Map, s) => {
                    if s.iter().all(|&c| c == ' ') {
                        Side::Open
                    } else {
                        Side::Wall
                    }
                }
                (_, ['-', '-', '-']) => Side::Wall,
                (_, [' ', ' ', ' ']) => Side::Open,
                (Format::Kerikun, [' ', '.', ' ']) => Side::Unknown,
                _ => {
                    let bad = seg.iter().position(|&c| c != ' ' && c != '-').unwrap_or(0);
                    let expected = match format {
                        Format::Kerikun => {
                            "a horizontal wall '---', an opening '   ' or an unknown wall ' . '"
                        }
                        _ => "a horizontal wall '---' or an opening '   '",
                    };
                    return Err(err(self.file, line, 4 * x + 2 + bad, expected));
                }
            };
            if y_above == 0 || y_above == self.height {
                self.enclosed &= side == Side::Wall;
            } else {
                apply(
                    &mut self.maze,
                    Cell::new(x as u8, y_above as u8),
                    Dir::South,
                    side,
                );
            }
        }
        Ok(())
    }

    /// A row of cells: vertical walls and the marks `S` and `G` of cell
    /// row `y`.
    fn cell_row(&mut self, line: usize, y: usize, chars: &[char]) -> Result<(), ParseError> {
        for x in 0..=self.width {
            let side = self.vertical(chars[4 * x], line, 4 * x + 1)?;
            if x == 0 || x == self.width {
                self.enclosed &= side == Side::Wall;
            } else {
                apply(&mut self.maze, Cell::new(x as u8, y as u8), Dir::West, side);
            }
        }
        for x in 0..self.width {
            let cell = Cell::new(x as u8, y as u8);
            match chars[4 * x + 2] {
                'S' if self.start.replace(cell).is_some() => {
                    return Err(err(
                        self.file,
                        line,
                        4 * x + 3,
                        "one start cell 'S' (found a second)",
                    ));
                }
                'G' => {
                    self.goals.insert(cell);
                    self.marks.push((cell, line, 4 * x + 3));
                }
                _ => {}
            }
        }
        Ok(())
    }

    /// A vertical wall's character `c` at `line`, `col`.
    fn vertical(&self, c: char, line: usize, col: usize) -> Result<Side, ParseError> {
        match (self.format, c) {
            (_, ' ') => Ok(Side::Open),
            (Format::Kerikun, '.') => Ok(Side::Unknown),
            (Format::Map, _) | (_, '|') => Ok(Side::Wall),
            (Format::Kerikun, _) => Err(err(
                self.file,
                line,
                col,
                "a vertical wall '|', an opening ' ' or an unknown wall '.'",
            )),
            _ => Err(err(
                self.file,
                line,
                col,
                "a vertical wall '|' or an opening ' '",
            )),
        }
    }

    /// The maze read: start (0, 0) unless marked, goals the centre unless
    /// marked, and never the start.
    fn finish(self) -> Result<MazeFile, ParseError> {
        let start = self.start.unwrap_or(Cell::new(0, 0));
        if let Some(&(c, line, column)) = self.marks.iter().find(|m| m.0 == start) {
            return Err(err(
                self.file,
                line,
                column,
                format!(
                    "a goal 'G' elsewhere than the start cell ({}, {})",
                    c.x, c.y
                ),
            ));
        }
        let goals = if self.goals.is_empty() {
            default_goals(self.file, self.width, self.height, start)?
        } else {
            self.goals
        };
        Ok(MazeFile {
            name: self.file.to_string(),
            maze: self.maze,
            start,
            goals,
            enclosed: self.enclosed,
        })
    }
}

/// The goal when a file marks none: the centre cells, less the start.
fn default_goals(
    file: &str,
    width: usize,
    height: usize,
    start: Cell,
) -> Result<CellSet, ParseError> {
    let mut goals = centre(width, height);
    goals.remove(start);
    if goals.is_empty() {
        return Err(err(
            file,
            0,
            0,
            format!(
                "a maze whose centre is not only its start cell ({width} × {height} has no other)"
            ),
        ));
    }
    Ok(goals)
}

fn apply(maze: &mut Maze, cell: Cell, dir: Dir, side: Side) {
    match side {
        Side::Unknown => maze.forget_wall(cell, dir),
        Side::Wall => {
            maze.set_wall(cell, dir, true);
        }
        Side::Open => {
            maze.set_wall(cell, dir, false);
        }
    }
}

/// One line of an mms `.num` file (`line_no` from 1): `X Y N E S W`.
fn num_line(line: &str, line_no: usize, file: &str) -> Result<[usize; 6], ParseError> {
    let mut fields = [0usize; 6];
    let mut count = 0;
    let mut col = 1;
    for word in line.split_whitespace() {
        let at = line[col - 1..].find(word).map_or(col, |p| col + p);
        if count == 6 {
            return Err(err(
                file,
                line_no,
                at,
                "6 numbers `X Y N E S W` (found more)",
            ));
        }
        fields[count] = word
            .parse()
            .map_err(|_| err(file, line_no, at, format!("a whole number, found '{word}'")))?;
        if count >= 2 && fields[count] > 1 {
            return Err(err(file, line_no, at, "a wall flag 0 or 1"));
        }
        count += 1;
        col = at + word.len();
    }
    if count < 6 {
        return Err(err(
            file,
            line_no,
            line.len() + 1,
            format!("6 numbers `X Y N E S W`, found {count}"),
        ));
    }
    if fields[0] >= MAX_SIDE || fields[1] >= MAX_SIDE {
        return Err(err(
            file,
            line_no,
            1,
            format!("coordinates below {MAX_SIDE}"),
        ));
    }
    Ok(fields)
}

fn parse_num(text: &str, file: &str) -> Result<MazeFile, ParseError> {
    let mut rows = Vec::new();
    for (i, line) in text.lines().enumerate() {
        if !line.trim().is_empty() {
            rows.push((i + 1, num_line(line, i + 1, file)?));
        }
    }
    if rows.is_empty() {
        return Err(err(file, 1, 1, "lines `X Y N E S W` (the file is empty)"));
    }
    let width = rows.iter().map(|r| r.1[0]).max().unwrap_or(0) + 1;
    let height = rows.iter().map(|r| r.1[1]).max().unwrap_or(0) + 1;
    let mut maze = Maze::new(width, height).expect("size checked above");
    let mut seen = vec![None; width * height];
    let mut enclosed = true;
    for &(line, f) in &rows {
        let cell = Cell::new(f[0] as u8, f[1] as u8);
        if let Some(prev) = seen[f[1] * width + f[0]].replace(line) {
            return Err(err(
                file,
                line,
                1,
                format!(
                    "each cell once; ({}, {}) is also on line {prev}",
                    f[0], f[1]
                ),
            ));
        }
        for (k, dir) in Dir::ALL.into_iter().enumerate() {
            let wall = f[2 + k] == 1;
            match maze.neighbour(cell, dir) {
                None => enclosed &= wall,
                Some(_) => {
                    if maze.side(cell, dir) != Side::Unknown
                        && (maze.side(cell, dir) == Side::Wall) != wall
                    {
                        return Err(err(
                            file,
                            line,
                            0,
                            format!(
                                "the {dir:?} side of ({}, {}) to agree with its neighbour's line",
                                f[0], f[1]
                            ),
                        ));
                    }
                    maze.set_wall(cell, dir, wall);
                }
            }
        }
    }
    if let Some(i) = seen.iter().position(Option::is_none) {
        return Err(err(
            file,
            0,
            0,
            format!(
                "a line for every cell of the {width} × {height} maze; ({}, {}) has none",
                i % width,
                i / width
            ),
        ));
    }
    Ok(MazeFile {
        name: file.to_string(),
        maze,
        start: Cell::new(0, 0),
        goals: default_goals(file, width, height, Cell::new(0, 0))?,
        enclosed,
    })
}

/// Writes a maze as micromouseonline/mazefiles text (the maze must be fully
/// known: that format has no unknown walls).
pub fn to_mazefiles(file: &MazeFile) -> Result<String, String> {
    draw(file, 'o', false, &CellSet::new())
}

/// Writes a maze as kerikun11 `.maze` text (`.` for unknown walls).
pub fn to_kerikun(file: &MazeFile) -> Result<String, String> {
    draw(file, '+', true, &CellSet::new())
}

/// The maze as mazefiles-style text with the cells of `path` marked `*`
/// (start `S` and goal `G` keep their marks; unknown walls show as `.`).
pub fn draw_path(file: &MazeFile, path: &[Cell]) -> String {
    let mut marked = CellSet::new();
    path.iter().for_each(|&c| marked.insert(c));
    draw(file, 'o', true, &marked).unwrap_or_else(|e| e)
}

fn draw(file: &MazeFile, post: char, unknown_ok: bool, marked: &CellSet) -> Result<String, String> {
    let m = &file.maze;
    let (w, h) = (m.width(), m.height());
    let mut out = String::new();
    let side = |c: Cell, d: Dir| -> Result<Side, String> {
        match m.side(c, d) {
            Side::Unknown if !unknown_ok => Err(format!(
                "({}, {}) {d:?} is unknown; this format has no unknown walls",
                c.x, c.y
            )),
            s => Ok(s),
        }
    };
    for row in (0..=h).rev() {
        // The post row on the south side of cell row `row` (the top: north).
        for x in 0..w {
            out.push(post);
            let s = if row == h {
                Side::Wall
            } else {
                side(Cell::new(x as u8, row as u8), Dir::South)?
            };
            out.push_str(match s {
                Side::Wall => "---",
                Side::Open => "   ",
                Side::Unknown => " . ",
            });
        }
        out.push(post);
        out.push('\n');
        if row == 0 {
            break;
        }
        let y = (row - 1) as u8;
        for x in 0..=w {
            let s = if x == w {
                Side::Wall
            } else {
                side(Cell::new(x as u8, y), Dir::West)?
            };
            out.push(match s {
                Side::Wall => '|',
                Side::Open => ' ',
                Side::Unknown => '.',
            });
            if x < w {
                let c = Cell::new(x as u8, y);
                let mark = if c == file.start {
                    'S'
                } else if file.goals.contains(c) {
                    'G'
                } else if marked.contains(c) {
                    '*'
                } else {
                    ' '
                };
                out.push(' ');
                out.push(mark);
                out.push(' ');
            }
        }
        out.push('\n');
    }
    Ok(out)
}
