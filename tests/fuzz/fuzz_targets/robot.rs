//! The robot reader never panics, and the firmware boots (or refuses with
//! an error) on every robot it accepts.
#![no_main]

use std::path::Path;

use firmware_core::{Cell, CellSet, Dir, Firmware, SearchConfig, Strategy, Tables};
use libfuzzer_sys::fuzz_target;
use mousetwin_files::robot::Robot;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let Ok(robot) = Robot::parse(Path::new("fuzz.ron"), text) else { return };
    let mut goals = CellSet::new();
    goals.insert(Cell::new(7, 7));
    let search = SearchConfig {
        width: 16,
        height: 16,
        start: Cell::new(0, 0),
        heading: Dir::North,
        goals,
        strategy: Strategy::Optimal,
        trips: 4,
    };
    for profile in robot.profiles.values() {
        let cfg = robot.firmware_config(profile, 180, 12.0, 1, 900.0);
        let tables = Tables::new(&cfg);
        let _ = Firmware::new(cfg, &tables, &search);
    }
});
