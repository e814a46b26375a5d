//! The mms mouse protocol: one command per line on the mouse's standard
//! output, one reply per line on its standard input, parsed as mms parses
//! it (`src/Window.cpp` of mackorone/mms: `dispatchCommand` and
//! `executeCommand`).
//!
//! mms drops a line it does not understand without a reply; so does the
//! host, and it reports the line. Where mms reads a number with Qt's
//! `toInt`, a number that does not parse reads 0 (so `moveForward x` is a
//! move of 0 cells, a crash) and the host reports the line as malformed.

/// Where a wall query looks, relative to the mouse's heading.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Look {
    /// `wallFront`.
    Front,
    /// `wallRight`.
    Right,
    /// `wallBack`.
    Back,
    /// `wallLeft`.
    Left,
    /// `wallFrontRight` (45° right).
    FrontRight,
    /// `wallBackRight` (135° right).
    BackRight,
    /// `wallBackLeft` (135° left).
    BackLeft,
    /// `wallFrontLeft` (45° left).
    FrontLeft,
}

impl Look {
    /// The direction looked in, in eighths of a turn clockwise from the
    /// heading.
    pub fn eighths(self) -> u8 {
        match self {
            Look::Front => 0,
            Look::FrontRight => 1,
            Look::Right => 2,
            Look::BackRight => 3,
            Look::Back => 4,
            Look::BackLeft => 5,
            Look::Left => 6,
            Look::FrontLeft => 7,
        }
    }
}

/// A turn command.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Turn {
    /// `turnLeft`, `turnLeft90`.
    Left90,
    /// `turnRight`, `turnRight90`.
    Right90,
    /// `turnLeft45`.
    Left45,
    /// `turnRight45`.
    Right45,
}

impl Turn {
    /// The turn in eighths of a turn clockwise (−2 is a quarter turn left).
    pub fn eighths(self) -> i8 {
        match self {
            Turn::Left90 => -2,
            Turn::Right90 => 2,
            Turn::Left45 => -1,
            Turn::Right45 => 1,
        }
    }
}

/// The statistics `getStat` names, in mms's order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Stat {
    /// `total-distance` (half-steps, see [`super::stats`]).
    TotalDistance,
    /// `total-effective-distance`.
    TotalEffectiveDistance,
    /// `total-turns`.
    TotalTurns,
    /// `current-run-distance`.
    CurrentRunDistance,
    /// `current-run-effective-distance`.
    CurrentRunEffectiveDistance,
    /// `current-run-turns`.
    CurrentRunTurns,
    /// `best-run-distance`.
    BestRunDistance,
    /// `best-run-effective-distance`.
    BestRunEffectiveDistance,
    /// `best-run-turns`.
    BestRunTurns,
    /// `score`.
    Score,
}

impl Stat {
    /// Every statistic, in mms's order.
    pub const ALL: [Stat; 10] = [
        Stat::TotalDistance,
        Stat::TotalEffectiveDistance,
        Stat::TotalTurns,
        Stat::CurrentRunDistance,
        Stat::CurrentRunEffectiveDistance,
        Stat::CurrentRunTurns,
        Stat::BestRunDistance,
        Stat::BestRunEffectiveDistance,
        Stat::BestRunTurns,
        Stat::Score,
    ];

    /// The name `getStat` takes.
    pub fn name(self) -> &'static str {
        match self {
            Stat::TotalDistance => "total-distance",
            Stat::TotalEffectiveDistance => "total-effective-distance",
            Stat::TotalTurns => "total-turns",
            Stat::CurrentRunDistance => "current-run-distance",
            Stat::CurrentRunEffectiveDistance => "current-run-effective-distance",
            Stat::CurrentRunTurns => "current-run-turns",
            Stat::BestRunDistance => "best-run-distance",
            Stat::BestRunEffectiveDistance => "best-run-effective-distance",
            Stat::BestRunTurns => "best-run-turns",
            Stat::Score => "score",
        }
    }

    /// Whether mms reports it as an integer.
    pub fn is_integer(self) -> bool {
        matches!(
            self,
            Stat::TotalDistance
                | Stat::TotalTurns
                | Stat::CurrentRunDistance
                | Stat::CurrentRunTurns
                | Stat::BestRunDistance
                | Stat::BestRunTurns
        )
    }
}

/// One command a mouse sent.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Command {
    /// `mazeWidth`.
    MazeWidth,
    /// `mazeHeight`.
    MazeHeight,
    /// `wallFront [N]` and the like: a wall within `half_steps` half-steps
    /// in that direction (1: the one at hand).
    Wall {
        /// The direction.
        look: Look,
        /// Half-steps away (mms's default 1).
        half_steps: i32,
    },
    /// `moveForward [N]` (2N half-steps) or `moveForwardHalf [N]`.
    Move {
        /// Half-steps asked for.
        half_steps: i32,
    },
    /// `turnLeft` and the like.
    Turn(Turn),
    /// `setWall X Y D` (`set`) or `clearWall X Y D`.
    MarkWall {
        /// Cell column.
        x: i32,
        /// Cell row.
        y: i32,
        /// `n`, `e`, `s` or `w`.
        dir: char,
        /// Set (else clear).
        set: bool,
    },
    /// `setColor X Y C`.
    SetColor {
        /// Cell column.
        x: i32,
        /// Cell row.
        y: i32,
        /// The colour's character.
        color: char,
    },
    /// `clearColor X Y`.
    ClearColor {
        /// Cell column.
        x: i32,
        /// Cell row.
        y: i32,
    },
    /// `clearAllColor`.
    ClearAllColor,
    /// `setText X Y TEXT`.
    SetText {
        /// Cell column.
        x: i32,
        /// Cell row.
        y: i32,
        /// The text, unprintable characters replaced by `?`.
        text: String,
    },
    /// `clearText X Y`.
    ClearText {
        /// Cell column.
        x: i32,
        /// Cell row.
        y: i32,
    },
    /// `clearAllText`.
    ClearAllText,
    /// `wasReset`.
    WasReset,
    /// `ackReset`.
    AckReset,
    /// `getStat NAME`.
    GetStat(Stat),
}

/// What a line parses to.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Parsed {
    /// A command as mms reads it.
    Command(Command),
    /// A command mms carries out, with an argument it read as 0 (why).
    Malformed(Command, String),
    /// A line mms drops without a reply (why).
    Invalid(String),
}

/// The colours `setColor` takes (mms's README, "Cell Color").
pub const COLORS: &str = "kbacgorwyBCAGRY";

/// Qt's `QString::toInt`: the number, or None (mms then uses 0).
fn to_int(s: &str) -> Option<i32> {
    s.trim().parse().ok()
}

/// Parses one line (without its newline; a `\r` is dropped, as mms does).
pub fn parse(line: &str) -> Parsed {
    let line = line.replace('\r', "");
    let tokens: Vec<&str> = line.split(' ').filter(|t| !t.is_empty()).collect();
    let Some(&name) = tokens.first() else {
        return Parsed::Invalid("an empty line".into());
    };
    let cell = |n: usize| -> Result<(i32, i32), String> {
        if tokens.len() != n {
            return Err(format!("{name} takes {} arguments", n - 1));
        }
        match (to_int(tokens[1]), to_int(tokens[2])) {
            (Some(x), Some(y)) => Ok((x, y)),
            _ => Err(format!("{name}: X and Y must be integers")),
        }
    };
    let annotation = |r: Result<Command, String>| match r {
        Ok(c) => Parsed::Command(c),
        Err(why) => Parsed::Invalid(why),
    };
    match name {
        "setWall" | "clearWall" => annotation(cell(4).and_then(|(x, y)| {
            let dir = single_char(tokens[3])
                .filter(|c| "nesw".contains(c.to_ascii_lowercase()))
                .ok_or_else(|| format!("{name}: D must be one of n, e, s, w"))?;
            Ok(Command::MarkWall {
                x,
                y,
                dir: dir.to_ascii_lowercase(),
                set: name == "setWall",
            })
        })),
        "setColor" => annotation(cell(4).and_then(|(x, y)| {
            let color = single_char(tokens[3])
                .filter(|c| COLORS.contains(*c))
                .ok_or_else(|| format!("setColor: C must be one of {COLORS}"))?;
            Ok(Command::SetColor { x, y, color })
        })),
        "clearColor" => annotation(cell(3).map(|(x, y)| Command::ClearColor { x, y })),
        "clearText" => annotation(cell(3).map(|(x, y)| Command::ClearText { x, y })),
        "clearAllColor" | "clearAllText" if tokens.len() != 1 => {
            Parsed::Invalid(format!("{name} takes no arguments"))
        }
        "clearAllColor" => Parsed::Command(Command::ClearAllColor),
        "clearAllText" => Parsed::Command(Command::ClearAllText),
        "setText" => parse_set_text(&line),
        _ => parse_queued(name, &tokens),
    }
}

fn single_char(s: &str) -> Option<char> {
    let mut chars = s.chars();
    let c = chars.next()?;
    chars.next().is_none().then_some(c)
}

/// `setText X Y TEXT`: the text is the rest of the line after the third
/// space, spaces and all; characters outside printable ASCII become `?`.
fn parse_set_text(line: &str) -> Parsed {
    let mut parts = line.splitn(4, ' ');
    let (_, x, y) = (parts.next(), parts.next(), parts.next());
    let text = parts.next().unwrap_or("");
    match (x.and_then(to_int), y.and_then(to_int)) {
        (Some(x), Some(y)) => Parsed::Command(Command::SetText {
            x,
            y,
            text: text
                .chars()
                .map(|c| if (' '..='~').contains(&c) { c } else { '?' })
                .collect(),
        }),
        _ => Parsed::Invalid("setText: X and Y must be integers".into()),
    }
}

/// The commands mms queues (the ones with a reply).
fn parse_queued(name: &str, tokens: &[&str]) -> Parsed {
    if tokens.len() > 2 {
        return Parsed::Invalid(format!("{name}: too many arguments"));
    }
    let arg = tokens.get(1).copied();
    let takes_arg = matches!(
        name,
        "getStat"
            | "moveForward"
            | "moveForwardHalf"
            | "wallFront"
            | "wallBack"
            | "wallLeft"
            | "wallRight"
            | "wallFrontRight"
            | "wallFrontLeft"
            | "wallBackRight"
            | "wallBackLeft"
    );
    if arg.is_some() && !takes_arg {
        return Parsed::Invalid(format!("{name} takes no argument"));
    }
    // An optional count: mms's default when absent, 0 when it does not parse.
    let count = |default: i32| match arg {
        None => (default, None),
        Some(a) => match to_int(a) {
            Some(n) => (n, None),
            None => (
                0,
                Some(format!("{name}: '{a}' is not an integer; mms reads 0")),
            ),
        },
    };
    let with = |c: Command, bad: Option<String>| match bad {
        None => Parsed::Command(c),
        Some(why) => Parsed::Malformed(c, why),
    };
    let look = match name {
        "wallFront" => Some(Look::Front),
        "wallRight" => Some(Look::Right),
        "wallBack" => Some(Look::Back),
        "wallLeft" => Some(Look::Left),
        "wallFrontRight" => Some(Look::FrontRight),
        "wallBackRight" => Some(Look::BackRight),
        "wallBackLeft" => Some(Look::BackLeft),
        "wallFrontLeft" => Some(Look::FrontLeft),
        _ => None,
    };
    if let Some(look) = look {
        let (half_steps, bad) = count(1);
        return with(Command::Wall { look, half_steps }, bad);
    }
    match name {
        "mazeWidth" => Parsed::Command(Command::MazeWidth),
        "mazeHeight" => Parsed::Command(Command::MazeHeight),
        "moveForward" => {
            let (cells, bad) = count(1);
            with(
                Command::Move {
                    half_steps: cells.saturating_mul(2),
                },
                bad,
            )
        }
        "moveForwardHalf" => {
            let (half_steps, bad) = count(1);
            with(Command::Move { half_steps }, bad)
        }
        "turnLeft" | "turnLeft90" => Parsed::Command(Command::Turn(Turn::Left90)),
        "turnRight" | "turnRight90" => Parsed::Command(Command::Turn(Turn::Right90)),
        "turnLeft45" => Parsed::Command(Command::Turn(Turn::Left45)),
        "turnRight45" => Parsed::Command(Command::Turn(Turn::Right45)),
        "wasReset" => Parsed::Command(Command::WasReset),
        "ackReset" => Parsed::Command(Command::AckReset),
        "getStat" => match arg.and_then(|a| Stat::ALL.into_iter().find(|s| s.name() == a)) {
            Some(stat) => Parsed::Command(Command::GetStat(stat)),
            None => Parsed::Invalid(format!(
                "getStat: expected one of {}",
                Stat::ALL.map(Stat::name).join(", ")
            )),
        },
        _ => Parsed::Invalid(format!("unknown command '{name}'")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cmd(line: &str) -> Command {
        match parse(line) {
            Parsed::Command(c) => c,
            other => panic!("{line}: {other:?}"),
        }
    }

    #[test]
    fn every_command_of_the_readme_parses_as_mms_reads_it() {
        assert_eq!(cmd("mazeWidth"), Command::MazeWidth);
        assert_eq!(cmd("mazeHeight\r"), Command::MazeHeight);
        assert_eq!(
            cmd("wallFront"),
            Command::Wall {
                look: Look::Front,
                half_steps: 1
            }
        );
        assert_eq!(
            cmd("wallBackLeft 3"),
            Command::Wall {
                look: Look::BackLeft,
                half_steps: 3
            }
        );
        assert_eq!(cmd("moveForward"), Command::Move { half_steps: 2 });
        assert_eq!(cmd("moveForward 5"), Command::Move { half_steps: 10 });
        assert_eq!(cmd("moveForwardHalf 3"), Command::Move { half_steps: 3 });
        assert_eq!(cmd("turnLeft90"), Command::Turn(Turn::Left90));
        assert_eq!(cmd("turnRight"), Command::Turn(Turn::Right90));
        assert_eq!(cmd("turnLeft45"), Command::Turn(Turn::Left45));
        assert_eq!(
            cmd("setWall 0 0 W"),
            Command::MarkWall {
                x: 0,
                y: 0,
                dir: 'w',
                set: true
            }
        );
        assert_eq!(
            cmd("setText 0 1 whoops  two"),
            Command::SetText {
                x: 0,
                y: 1,
                text: "whoops  two".into()
            }
        );
        assert_eq!(cmd("getStat score"), Command::GetStat(Stat::Score));
        assert_eq!(cmd("ackReset"), Command::AckReset);
        // The cell annotations get no reply: they are applied, not answered.
        let mut a = crate::mms::annotations::Annotations::default();
        assert!(a.apply(&cmd("clearAllText"), (4, 4)));
        assert!(!a.apply(&cmd("wasReset"), (4, 4)));
    }

    #[test]
    fn lines_mms_drops_are_invalid_and_bad_numbers_are_malformed() {
        for line in [
            "",
            "dance",
            "turnLeft 2",
            "mazeWidth 1 2",
            "setColor 1 2 z",
            "setWall 1 x n",
            "getStat speed",
        ] {
            assert!(matches!(parse(line), Parsed::Invalid(_)), "{line:?}");
        }
        assert!(matches!(
            parse("moveForward two"),
            Parsed::Malformed(Command::Move { half_steps: 0 }, _)
        ));
    }
}
