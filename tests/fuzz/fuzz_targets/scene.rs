//! The scene reader never panics, nor do the checks of a scene's faults
//! against the default robot.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use mousetwin_files::scene::{self, Scene};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let path = Path::new("fuzz.ron");
    if let Ok((s, _)) = Scene::parse(path, text) {
        let _ = s.faults.check(path, text, &scene::builtin().robot);
    }
});
