//! The mms `.num` reader never panics.
#![no_main]

use libfuzzer_sys::fuzz_target;
use mousetwin_files::mazefile::{self, Format};

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = mazefile::parse(text, "fuzz.num", Format::Num);
    }
});
