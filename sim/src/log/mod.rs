//! What a run leaves to look at: the frames and events the twins record
//! ([`record`]), written to MCAP ([`mcap`]) and to Rerun ([`rerun`]), and
//! an SVG picture of a run ([`picture`]).

pub mod mcap;
pub mod picture;
pub mod record;
pub mod rerun;
