//! The mazefiles text reader never panics, and a maze it reads writes
//! back to text that reads as the same maze.
#![no_main]

use libfuzzer_sys::fuzz_target;
use mousetwin_files::mazefile::{self, Format};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let Ok(file) = mazefile::parse(text, "fuzz.txt", Format::Mazefiles) else { return };
    if let Ok(written) = mazefile::to_mazefiles(&file) {
        let again = mazefile::parse(&written, "again.txt", Format::Mazefiles)
            .unwrap_or_else(|e| panic!("the written maze does not read: {e}\n{written}"));
        assert!(again.maze == file.maze, "walls changed\n{written}");
        assert_eq!((again.start, again.goals), (file.start, file.goals));
    }
});
