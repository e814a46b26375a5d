//! `flood-centripetal`, the thesis' choice (§3.6): depth-first with the
//! quadrant table's preference towards the centre at a fork; at a dead end,
//! back to the last branch cell that still has an unexplored way, over the
//! shortest known path.

use super::{Brain, FRL};
use crate::maze::{CellSet, Dir, MAX_CELLS, Rel};

impl Brain {
    /// The thesis' quadrant table (§3.6): the preference order at a fork
    /// for the mouse's quadrant and heading, towards the centre first.
    fn centripetal_order(&self) -> [Rel; 4] {
        const FL: [Rel; 4] = [Rel::Front, Rel::Left, Rel::Right, Rel::Back];
        const FR: [Rel; 4] = FRL;
        const LH: [Rel; 4] = [Rel::Left, Rel::Front, Rel::Right, Rel::Back];
        const RH: [Rel; 4] = [Rel::Right, Rel::Front, Rel::Left, Rel::Back];
        let right = self.pos.x as usize >= self.maze.width() / 2;
        let upper = self.pos.y as usize >= self.maze.height() / 2;
        // Columns N, E, S, W.
        let row = match (right, upper) {
            (true, false) => [FL, LH, RH, FR],
            (true, true) => [LH, RH, FR, FL],
            (false, false) => [FR, FL, LH, RH],
            (false, true) => [RH, FR, FL, LH],
        };
        row[self.heading as usize]
    }

    /// One centripetal step. The back-tracking target is kept until
    /// reached, so that the walk there cannot flip between targets.
    pub(super) fn centripetal_step(&mut self) -> Option<Rel> {
        let order = self.centripetal_order();
        if let Some(rel) = self.take_branch(&order) {
            return Some(rel);
        }
        let mut target = CellSet::new();
        if let Some(t) = self.backtrack_to
            && t != self.pos
            && self.unexplored_branch(t, Dir::North, &FRL).is_some()
        {
            target.insert(t);
            return self.step_to_known(&target);
        }
        self.backtrack_to = None;
        let mut cell = self.pos;
        for _ in 0..MAX_CELLS {
            let Some(dir) = self.parent(cell) else { break };
            let Some(up) = self.maze.neighbour(cell, dir) else {
                break;
            };
            cell = up;
            if self.unexplored_branch(cell, Dir::North, &FRL).is_some() {
                target.insert(cell);
                self.backtrack_to = Some(cell);
                break;
            }
        }
        if target.is_empty() {
            target = self.frontier();
        }
        self.step_to_known(&target)
    }
}

#[cfg(test)]
mod tests {
    use super::super::Strategy;
    use super::super::tests::brain;
    use crate::maze::{Cell, Dir, Rel};

    #[test]
    fn the_fork_order_follows_the_quadrant_table() {
        use Rel::{Front as F, Left as L, Right as R};
        let cases = [
            // (x, y, heading, first three preferences), thesis §3.6 table.
            (12, 3, Dir::North, [F, L, R]),
            (12, 3, Dir::East, [L, F, R]),
            (12, 3, Dir::South, [R, F, L]),
            (12, 3, Dir::West, [F, R, L]),
            (12, 12, Dir::North, [L, F, R]),
            (12, 12, Dir::East, [R, F, L]),
            (12, 12, Dir::South, [F, R, L]),
            (12, 12, Dir::West, [F, L, R]),
            (3, 3, Dir::North, [F, R, L]),
            (3, 3, Dir::East, [F, L, R]),
            (3, 3, Dir::South, [L, F, R]),
            (3, 3, Dir::West, [R, F, L]),
            (3, 12, Dir::North, [R, F, L]),
            (3, 12, Dir::East, [F, R, L]),
            (3, 12, Dir::South, [F, L, R]),
            (3, 12, Dir::West, [L, F, R]),
        ];
        for (x, y, h, want) in cases {
            let b = brain(Strategy::FloodCentripetal, x, y, h);
            let order = b.centripetal_order();
            assert_eq!(order[..3], want, "({x}, {y}) heading {h:?}");
            assert_eq!(order[3], Rel::Back);
            // The first preference leads one cell nearer the centre of the
            // 16 × 16 maze (doubled coordinates: the centre is at 15, 15).
            let dist = |c: Cell| (2 * c.x as i32 - 15).abs() + (2 * c.y as i32 - 15).abs();
            let here = Cell::new(x, y);
            let first = b.maze().neighbour(here, h.turn(order[0])).unwrap();
            assert!(
                dist(first) < dist(here),
                "({x}, {y}) heading {h:?}: {:?} leads away from the centre",
                order[0]
            );
        }
    }
}
