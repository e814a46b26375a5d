//! Reading and writing maze files, good and bad.

use firmware_core::{Cell, Dir, Side};
use mousetwin::mazefile::{self, Format, ParseError};

const SMALL: &str = "\
o---o---o---o---o
| G |           |
o   o   o   o---o
|       |       |
o---o---o---o   o
|               |
o   o---o---o   o
| S |           |
o---o---o---o---o
";

fn parse(text: &str, format: Format) -> Result<mazefile::MazeFile, ParseError> {
    mazefile::parse(text, "test.txt", format)
}

#[test]
fn mazefiles_text_reads_walls_start_and_goal() {
    let m = parse(SMALL, Format::Mazefiles).unwrap();
    assert_eq!((m.maze.width(), m.maze.height()), (4, 4));
    assert_eq!(m.start, Cell::new(0, 0));
    assert!(m.goals.contains(Cell::new(0, 3)));
    assert_eq!(m.goals.len(), 1);
    assert_eq!(m.start_heading(), Dir::North);
    assert_eq!(m.maze.side(Cell::new(0, 0), Dir::East), Side::Wall);
    assert_eq!(m.maze.side(Cell::new(0, 0), Dir::North), Side::Open);
    assert_eq!(m.maze.side(Cell::new(3, 2), Dir::North), Side::Wall);
    assert_eq!(m.maze.side(Cell::new(3, 2), Dir::South), Side::Open);
    assert!(m.enclosed && m.maze.is_complete());
}

#[test]
fn writing_mazefiles_text_gives_back_the_same_file() {
    let m = parse(SMALL, Format::Mazefiles).unwrap();
    assert_eq!(mazefile::to_mazefiles(&m).unwrap(), SMALL);
}

#[test]
fn kerikun_map_and_num_formats_read_the_same_maze() {
    let kerikun = SMALL.replace('o', "+");
    let a = parse(SMALL, Format::Mazefiles).unwrap();
    let b = parse(&kerikun, Format::Kerikun).unwrap();
    let c = parse(&kerikun.replace(['-', '|'], "#"), Format::Map).unwrap();
    assert_eq!(a.maze, b.maze);
    assert_eq!(a.maze, c.maze);
    let mut num = String::new();
    for cell in a.maze.cells() {
        let w = |d| u8::from(a.maze.side(cell, d) == Side::Wall);
        num += &format!(
            "{} {} {} {} {} {}\n",
            cell.x,
            cell.y,
            w(Dir::North),
            w(Dir::East),
            w(Dir::South),
            w(Dir::West)
        );
    }
    let d = parse(&num, Format::Num).unwrap();
    assert_eq!(a.maze, d.maze);
    // kerikun text round-trips as well.
    assert_eq!(mazefile::to_kerikun(&b).unwrap(), kerikun);
}

#[test]
fn kerikun_unknown_walls_stay_unknown() {
    let text = "\
+---+---+
|   . G |
+ . +---+
| S |   |
+---+---+
";
    let m = parse(text, Format::Kerikun).unwrap();
    assert_eq!(m.maze.side(Cell::new(0, 1), Dir::East), Side::Unknown);
    assert_eq!(m.maze.side(Cell::new(0, 1), Dir::South), Side::Unknown);
    assert!(!m.maze.is_complete());
    assert!(mazefile::to_mazefiles(&m).unwrap_err().contains("unknown"));
    assert_eq!(mazefile::to_kerikun(&m).unwrap(), text);
}

fn error(text: &str, format: Format) -> ParseError {
    parse(text, format).expect_err("malformed input must be refused")
}

#[test]
fn a_truncated_file_names_the_missing_line() {
    let cut: String = SMALL.lines().take(6).map(|l| format!("{l}\n")).collect();
    let e = error(&cut, Format::Mazefiles);
    assert_eq!(e.line, 7);
    assert!(e.expected.contains("post row"), "{e}");
    assert!(e.to_string().starts_with("test.txt:7:"), "{e}");
}

#[test]
fn a_ragged_post_row_is_refused_at_the_first_missing_post() {
    let ragged = SMALL.replace("o---o---o---o   o\n", "o---o---o\n");
    let e = error(&ragged, Format::Mazefiles);
    assert_eq!((e.line, e.column), (5, 13), "{e}");
    assert!(e.expected.contains("post 'o'"), "{e}");
}

#[test]
fn a_too_long_line_and_a_bad_wall_character_are_errors_with_columns() {
    let long = SMALL.replace("| S |           |", "| S |           |   |");
    let e = error(&long, Format::Mazefiles);
    assert_eq!((e.line, e.column), (8, 18), "{e}");
    let bad = SMALL.replace("o   o---o---o   o", "o   o-x-o---o   o");
    let e = error(&bad, Format::Mazefiles);
    assert_eq!((e.line, e.column), (7, 7), "{e}");
    assert!(e.expected.contains("'---'"), "{e}");
    let post = SMALL.replace("o---o---o---o   o", "o---o---x---o   o");
    let e = error(&post, Format::Mazefiles);
    assert_eq!((e.line, e.column), (5, 9));
    assert!(e.expected.contains("post"));
}

#[test]
fn non_ascii_input_is_refused_at_its_column() {
    let text = SMALL.replace("| G |", "| é |");
    let e = error(&text, Format::Mazefiles);
    assert_eq!((e.line, e.column), (2, 3), "{e}");
    assert!(e.expected.contains("ASCII"));
}

#[test]
fn wrong_sizes_are_refused() {
    let e = error("o---o--\n|   |\no---o\n", Format::Mazefiles);
    assert_eq!(e.line, 1);
    assert!(e.expected.contains("4 × width + 1"), "{e}");
    let wide = format!("{}o\n", "o---".repeat(33));
    let cells = format!("|{}\n", "    ".repeat(33));
    let e = error(&format!("{wide}{cells}{wide}"), Format::Mazefiles);
    assert!(e.expected.contains("at most 32"), "{e}");
    let e = error("", Format::Mazefiles);
    assert!(e.expected.contains("empty"));
    let e = error("\n\n", Format::Kerikun);
    assert!(e.expected.contains("empty"));
}

#[test]
fn a_gap_in_the_outer_wall_reads_but_is_not_enclosed() {
    let ragged = SMALL.replace("|       |       |\n", "|       |       \n");
    let m = parse(&ragged, Format::Mazefiles).unwrap();
    assert!(!m.enclosed);
    // The model closes the boundary: the mouse cannot leave the maze.
    assert_eq!(m.maze.side(Cell::new(3, 2), Dir::East), Side::Wall);
}

#[test]
fn num_errors_name_the_line_and_column() {
    let e = error("0 0 1 0 1 1\n0 1 x 0 0 1\n", Format::Num);
    assert_eq!((e.line, e.column), (2, 5), "{e}");
    let e = error("0 0 1 0 1\n", Format::Num);
    assert!(e.expected.contains("6 numbers"), "{e}");
    let e = error("0 0 1 0 1 1\n0 0 1 0 1 1\n", Format::Num);
    assert!(e.expected.contains("each cell once"), "{e}");
    let e = error("0 0 0 1 1 1\n0 1 1 1 0 1\n1 0 0 1 1 1\n", Format::Num);
    // (1, 0) West = 1 disagrees with (0, 0) East = 1? Both walls: agree.
    // A missing cell (1, 1) is the error here.
    assert!(e.expected.contains("(1, 1) has none"), "{e}");
    let e = error(
        "0 0 0 1 1 1\n0 1 1 0 0 1\n1 0 0 1 1 0\n1 1 1 1 0 0\n",
        Format::Num,
    );
    assert!(e.expected.contains("agree"), "{e}");
    let e = error("0 0 2 0 0 0\n", Format::Num);
    assert!(e.expected.contains("0 or 1"));
}

#[test]
fn files_are_read_by_extension_and_io_errors_name_the_file() {
    let dir = std::env::temp_dir().join(format!("mousetwin-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("small.maze");
    std::fs::write(&p, SMALL.replace('o', "+")).unwrap();
    assert_eq!(mazefile::read(&p).unwrap().maze.width(), 4);
    let missing = dir.join("missing.txt");
    let e = mazefile::read(&missing).unwrap_err().to_string();
    assert!(e.contains("missing.txt"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn every_shared_maze_file_reads_back_the_same_or_fails_with_a_located_error() {
    for set in ["classic", "halfsize", "training", "kerikun"] {
        let Some(dir) = mousetwin_tests::shared_mazes(set) else {
            continue;
        };
        for p in mousetwin::maze::maze_paths(&[dir]).unwrap() {
            match mazefile::read(&p) {
                Ok(m) => {
                    // Written out and read again (kerikun keeps unknown
                    // walls), it is the same maze: walls, start and goals.
                    let text = mazefile::to_kerikun(&m).unwrap();
                    let back = mazefile::parse(&text, "back.maze", Format::Kerikun).unwrap();
                    assert_eq!(
                        (&back.maze, back.start, &back.goals),
                        (&m.maze, m.start, &m.goals),
                        "{}",
                        p.display()
                    );
                }
                Err(e) => {
                    let s = e.to_string();
                    assert!(
                        s.contains(&p.display().to_string()) && s.contains("expected"),
                        "{s}"
                    );
                }
            }
        }
    }
}

#[test]
fn no_single_character_change_makes_a_reader_panic() {
    // Every position of a valid file, replaced by each of a set of awkward
    // characters, in every format: an answer (Ok or a located Err), never a
    // panic.
    let kerikun = SMALL.replace('o', "+");
    let num = "0 0 0 1 1 1\n0 1 1 0 0 1\n1 0 0 0 1 1\n1 1 1 1 0 0\n";
    for (text, format) in [
        (SMALL, Format::Mazefiles),
        (kerikun.as_str(), Format::Kerikun),
        (kerikun.as_str(), Format::Map),
        (num, Format::Num),
    ] {
        for (i, _) in text.char_indices() {
            for c in [
                '\n', ' ', 'o', '+', '|', '-', '.', 'G', 'S', '9', 'ß', '\t', '\r',
            ] {
                let mut t = String::from(&text[..i]);
                t.push(c);
                t.push_str(&text[i + 1..]);
                if let Err(e) = parse(&t, format) {
                    assert!(e.line <= t.lines().count() + 1, "{e}");
                }
                // Truncation at every point.
                let _ = parse(&text[..i], format);
            }
        }
    }
}

#[test]
fn the_start_cell_is_never_a_goal() {
    // A 'G' on the start cell (found by the kerikun fuzz target: written
    // back, the start's 'S' hid the goal and the maze read differently).
    let text = "+---+---+---+---+\n| G         |   |\n+---+---+---+---+\n";
    let e = mazefile::parse(text, "g.maze", Format::Kerikun).unwrap_err();
    assert_eq!((e.line, e.column), (2, 3), "{e}");
    assert!(
        e.to_string()
            .contains("elsewhere than the start cell (0, 0)"),
        "{e}"
    );
    // With no 'G', the centre less the start is the goal; a 2 × 2 maze
    // writes and reads back the same.
    let two = "o---o---o\n|       |\no   o---o\n| S     |\no---o---o\n";
    let m = parse(two, Format::Mazefiles).unwrap();
    assert_eq!(m.goals.len(), 3);
    assert!(!m.goals.contains(m.start));
    let again = parse(&mazefile::to_mazefiles(&m).unwrap(), Format::Mazefiles).unwrap();
    assert_eq!(
        (again.maze, again.start, again.goals),
        (m.maze, m.start, m.goals)
    );
    // A 1 × 1 maze has no goal but its start.
    let e = parse("o---o\n| S |\no---o\n", Format::Mazefiles).unwrap_err();
    assert!(e.to_string().contains("1 × 1 has no other"), "{e}");
}
