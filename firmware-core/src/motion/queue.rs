//! The queue of motion segments both motors take their legs from: each
//! motor takes the next segment when its leg ends, so that the wheels stay
//! paired segment by segment, and a segment leaves the queue once both
//! have taken it. The main loop pushes segments as it decides and releases
//! them to the motors when its work is done: a motor never starts motion
//! the main loop is still deciding.

use super::motor::Leg;

/// Segments the queue holds: a move queues at most three (a straight, an
/// arc and a straight out; or a stop, a pivot and a straight), and the
/// next move is queued while the last one is still driven.
pub(crate) const QUEUE: usize = 6;

/// Both wheels' legs of one piece of motion.
#[derive(Clone, Copy)]
pub(crate) struct Segment {
    /// The left and right wheels' legs.
    pub legs: [Leg; 2],
    /// Read the walls and decide near its end.
    pub decide: bool,
    /// What the segment is, if a straight (both wheels forward); else an
    /// arc or a pivot.
    pub straight: Option<Straight>,
}

impl Segment {
    /// A straight of this kind.
    pub fn is(&self, kind: Straight) -> bool {
        self.straight == Some(kind)
    }

    /// A straight at speed, which post fixes and the heading measurement
    /// apply to (not the stop on the front wall); posture correction
    /// applies to these and, in fast runs, to the stop as well.
    pub fn at_speed(&self) -> bool {
        self.straight.is_some_and(|k| k != Straight::Stop)
    }
}

/// What a straight is for, which says what may fix its length.
#[derive(Clone, Copy, PartialEq, Eq)]
pub(crate) enum Straight {
    /// A move's straight to a cell edge, with the decision near its end:
    /// the front wall's edge level fixes where the edge is (before the
    /// decision and after it).
    ToEdge,
    /// A turn's lead-in toward a front wall the decision read: a mouse
    /// late to the edge sees the wall's edge level on it, which then
    /// fixes where the arc begins.
    LeadIn,
    /// Any other straight at speed: a lead-in with no front wall, a brake.
    Plain,
    /// To rest, aligned on the front wall.
    Stop,
}

/// The queue had no room: the segment was not queued.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Full;

/// A ring of [`QUEUE`] segments with one read position per motor.
#[derive(Clone, Copy)]
pub(crate) struct MotionQueue {
    slots: [Option<Segment>; QUEUE],
    start: usize,
    len: usize,
    /// Segments, from the front, the motors may take.
    released: usize,
    /// Segments each motor has taken from the front.
    taken: [usize; 2],
}

impl MotionQueue {
    /// An empty queue.
    pub const fn new() -> MotionQueue {
        MotionQueue {
            slots: [None; QUEUE],
            start: 0,
            len: 0,
            released: 0,
            taken: [0; 2],
        }
    }

    /// Queues `seg` behind the others, or says that there is no room.
    pub fn push(&mut self, seg: Segment) -> Result<(), Full> {
        if self.len == QUEUE {
            return Err(Full);
        }
        self.slots[(self.start + self.len) % QUEUE] = Some(seg);
        self.len += 1;
        Ok(())
    }

    /// Lets the motors take every segment pushed so far.
    pub fn release(&mut self) {
        self.released = self.len;
    }

    /// Whether segments were pushed that the motors may not take yet.
    pub fn held(&self) -> bool {
        self.released < self.len
    }

    /// Whether motor `m` has no released segment left to take.
    pub fn dry(&self, m: usize) -> bool {
        self.taken[m] >= self.released
    }

    /// Whether both motors are on the same segment (neither has taken
    /// the next one yet).
    pub fn paired(&self) -> bool {
        self.taken[0] == self.taken[1]
    }

    /// The next released segment for motor `m` (0 left, 1 right).
    pub fn take(&mut self, m: usize) -> Option<Segment> {
        if self.dry(m) {
            return None;
        }
        let seg = self.slots[(self.start + self.taken[m]) % QUEUE];
        self.taken[m] += 1;
        while self.taken[0] > 0 && self.taken[1] > 0 {
            self.start = (self.start + 1) % QUEUE;
            self.len -= 1;
            self.released -= 1;
            self.taken[0] -= 1;
            self.taken[1] -= 1;
        }
        seg
    }

    /// Forgets every segment queued.
    pub fn clear(&mut self) {
        self.len = 0;
        self.released = 0;
        self.taken = [0; 2];
    }

    /// Whether nothing is queued.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
}
