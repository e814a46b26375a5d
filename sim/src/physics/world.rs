//! The rapier2d world: the maze's walls and posts as fixed colliders, the
//! mouse as one dynamic body, seen from above with no gravity in the plane.

use firmware_core::{Cell, Dir, Side};
use rapier2d::prelude::*;

use crate::mazefile::MazeFile;
use crate::robot::Robot;

/// Classic maze pitch, m.
pub const CELL_M: f64 = 0.18;
/// Wall (and post) thickness, m.
pub const WALL_M: f64 = 0.012;

/// A planar pose: position of the axle midpoint (m) and heading (rad, 0
/// along +x, counter-clockwise).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// x, m.
    pub x: f64,
    /// y, m.
    pub y: f64,
    /// Heading, rad.
    pub heading: f64,
}

impl Pose {
    /// A body-frame point (m) in the world frame.
    pub fn apply(&self, (bx, by): (f64, f64)) -> (f64, f64) {
        let (s, c) = self.heading.sin_cos();
        (self.x + c * bx - s * by, self.y + s * bx + c * by)
    }

    /// The maze cell the axle midpoint is over.
    pub fn cell(&self) -> Option<Cell> {
        let (cx, cy) = ((self.x / CELL_M).floor(), (self.y / CELL_M).floor());
        (0.0..32.0)
            .contains(&cx)
            .then_some(())
            .filter(|_| (0.0..32.0).contains(&cy))
            .map(|_| Cell::new(cx as u8, cy as u8))
    }
}

/// The pose of the mouse at rest at a cell's centre facing `dir`.
pub fn cell_pose(cell: Cell, dir: Dir) -> Pose {
    let heading = match dir {
        Dir::East => 0.0,
        Dir::North => std::f64::consts::FRAC_PI_2,
        Dir::West => std::f64::consts::PI,
        Dir::South => -std::f64::consts::FRAC_PI_2,
    };
    Pose {
        x: (cell.x as f64 + 0.5) * CELL_M,
        y: (cell.y as f64 + 0.5) * CELL_M,
        heading,
    }
}

/// The wall rectangles of a maze: (centre x, centre y, half width, half
/// height), m; posts at every lattice point, a wall between two posts.
pub fn wall_boxes(file: &MazeFile) -> Vec<(f64, f64, f64, f64)> {
    let (w, h) = (file.maze.width(), file.maze.height());
    let (half_t, half_l) = (WALL_M / 2.0, (CELL_M - WALL_M) / 2.0);
    let mut boxes = Vec::new();
    for x in 0..=w {
        for y in 0..=h {
            boxes.push((x as f64 * CELL_M, y as f64 * CELL_M, half_t, half_t));
        }
    }
    let wall = |c: Cell, d: Dir| file.maze.side(c, d) != Side::Open;
    for x in 0..w {
        for y in 0..h {
            let c = Cell::new(x as u8, y as u8);
            let (x0, y0) = (x as f64 * CELL_M, y as f64 * CELL_M);
            if wall(c, Dir::South) {
                boxes.push((x0 + CELL_M / 2.0, y0, half_l, half_t));
            }
            if wall(c, Dir::West) {
                boxes.push((x0, y0 + CELL_M / 2.0, half_t, half_l));
            }
            if y + 1 == h && wall(c, Dir::North) {
                boxes.push((x0 + CELL_M / 2.0, y0 + CELL_M, half_l, half_t));
            }
            if x + 1 == w && wall(c, Dir::East) {
                boxes.push((x0 + CELL_M, y0 + CELL_M / 2.0, half_t, half_l));
            }
        }
    }
    boxes
}

/// The physics world with the mouse in it.
pub struct World {
    physics: PhysicsWorld,
    body: RigidBodyHandle,
    chassis: ColliderHandle,
    walls: Option<ColliderHandle>,
    /// The parts of the walls' compound (all axis-aligned boxes) as
    /// world-frame boxes, for the IR rays.
    parts: Vec<parry2d::bounding_volume::Aabb>,
    /// For each maze cell (row-major), the parts that touch its square:
    /// the IR rays' broad phase (see [`World::ray`]).
    cell_parts: Vec<Vec<u16>>,
    size: (i64, i64),
    com_ahead: f64,
}

fn v2(x: f64, y: f64) -> Vector {
    Vector::new(x as Real, y as Real)
}

/// For each cell of `file` (row-major), the wall boxes that touch its
/// square: the IR rays' broad phase.
fn parts_by_cell(file: &MazeFile) -> Vec<Vec<u16>> {
    let (w, h) = (file.maze.width() as i64, file.maze.height() as i64);
    let mut cell_parts = vec![Vec::new(); (w * h) as usize];
    for (i, &(x, y, hx, hy)) in wall_boxes(file).iter().enumerate() {
        let span = |lo: f64, hi: f64, n: i64| {
            ((lo / CELL_M).floor() as i64).max(0)..=((hi / CELL_M).floor() as i64).min(n - 1)
        };
        for cy in span(y - hy, y + hy, h) {
            for cx in span(x - hx, x + hx, w) {
                cell_parts[(cy * w + cx) as usize].push(i as u16);
            }
        }
    }
    cell_parts
}

/// The walls and posts of `file` as one fixed compound collider (the
/// broad phase then tracks two colliders, and parry's own tree finds the
/// boxes), and its parts as world-frame boxes.
fn insert_walls(
    physics: &mut PhysicsWorld,
    file: &MazeFile,
) -> (ColliderHandle, Vec<parry2d::bounding_volume::Aabb>) {
    let ground = physics.insert_body(RigidBodyBuilder::fixed());
    let boxes = wall_boxes(file)
        .into_iter()
        .map(|(x, y, hx, hy)| {
            (
                Pose2::from_translation(v2(x, y)),
                SharedShape::cuboid(hx as Real, hy as Real),
            )
        })
        .collect();
    let walls =
        physics.insert_collider(ColliderBuilder::compound(boxes).friction(0.3), Some(ground));
    let collider = &physics.colliders[walls];
    let parts = collider
        .shape()
        .as_compound()
        .map_or(Vec::new(), |compound| {
            compound
                .shapes()
                .iter()
                .map(|(pose, shape)| shape.compute_aabb(&(collider.position() * pose)))
                .collect()
        });
    (walls, parts)
}

impl World {
    /// A world with the walls of `maze` (or an open floor) and the mouse at
    /// `pose`, at rest; physics steps of `dt` seconds.
    pub fn new(maze: Option<&MazeFile>, robot: &Robot, pose: Pose, dt: f64) -> World {
        let mut physics = PhysicsWorld::new();
        physics.gravity = Vector::ZERO;
        physics.integration_parameters.dt = dt as Real;
        physics.integration_parameters.length_unit = 0.1;
        // One solver pass per step: at 1 kHz a step is already shorter than
        // each of the four substeps rapier's default takes at 60 Hz, and the
        // only constraints are the rare wall contacts of one body.
        physics.integration_parameters.num_solver_iterations = 1;
        physics.integration_parameters.max_ccd_substeps = 0;
        let mut cell_parts = Vec::new();
        let mut parts = Vec::new();
        let mut size = (0, 0);
        let walls = maze.map(|file| {
            let (w, h) = (file.maze.width() as i64, file.maze.height() as i64);
            size = (w, h);
            cell_parts = parts_by_cell(file);
            let (walls, boxes) = insert_walls(&mut physics, file);
            parts = boxes;
            walls
        });
        let com = robot.com_ahead_mm / 1000.0;
        let points = robot
            .outline_mm
            .iter()
            .map(|&(x, y)| v2(x / 1000.0, y / 1000.0))
            .collect();
        let chassis = ColliderBuilder::convex_polyline(points)
            .expect("the robot check proved the outline convex")
            .density(0.0)
            .friction(0.3)
            .restitution(0.0);
        let body = RigidBodyBuilder::dynamic()
            .pose(Pose2::new(v2(pose.x, pose.y), pose.heading as Real))
            .additional_mass_properties(MassProperties::new(
                v2(com, 0.0),
                robot.mass_kg as Real,
                robot.yaw_inertia_kg_m2 as Real,
            ))
            .can_sleep(false);
        let (body, chassis) = physics.insert(body, chassis);
        World {
            physics,
            body,
            chassis,
            walls,
            parts,
            cell_parts,
            size,
            com_ahead: com,
        }
    }

    fn rb(&self) -> &RigidBody {
        &self.physics.bodies[self.body]
    }

    /// The mouse's pose (axle midpoint).
    pub fn pose(&self) -> Pose {
        let p = self.rb().position();
        Pose {
            x: p.translation.x as f64,
            y: p.translation.y as f64,
            heading: p.rotation.angle() as f64,
        }
    }

    /// Velocity of the centre of mass (m/s) and yaw rate (rad/s).
    pub fn velocity(&self) -> ((f64, f64), f64) {
        let v = self.rb().linvel();
        ((v.x as f64, v.y as f64), self.rb().angvel() as f64)
    }

    /// How far the centre of mass is ahead of the axle midpoint, m.
    pub fn com_ahead(&self) -> f64 {
        self.com_ahead
    }

    /// Applies an impulse (N·s) at the centre of mass and an angular
    /// impulse (N·m·s) to the mouse.
    pub fn push(&mut self, impulse: (f64, f64), angular: f64) {
        let body = &mut self.physics.bodies[self.body];
        body.apply_impulse(v2(impulse.0, impulse.1), true);
        body.apply_torque_impulse(angular as Real, true);
    }

    /// Sets the mouse's velocity (m/s) and yaw rate (rad/s), for replaying
    /// a path.
    pub fn drive(&mut self, velocity: (f64, f64), yaw_rate: f64) {
        let body = &mut self.physics.bodies[self.body];
        body.set_linvel(v2(velocity.0, velocity.1), true);
        body.set_angvel(yaw_rate as Real, true);
    }

    /// Puts the mouse at `pose`, at rest.
    pub fn place(&mut self, pose: Pose) {
        let body = &mut self.physics.bodies[self.body];
        body.set_position(Pose2::new(v2(pose.x, pose.y), pose.heading as Real), true);
        body.set_linvel(Vector::ZERO, true);
        body.set_angvel(0.0, true);
    }

    /// One physics step.
    pub fn step(&mut self) {
        self.physics.step();
    }

    /// Whether the chassis touches a wall or post now.
    pub fn touching(&self) -> bool {
        self.physics
            .narrow_phase
            .contact_pairs_with(self.chassis)
            .any(|pair| {
                pair.find_deepest_contact()
                    .is_some_and(|(_, c)| c.dist <= 1e-4)
            })
    }

    /// The smallest distance from the chassis to a wall or post, m (zero
    /// when touching); None on an open floor.
    pub fn clearance(&self) -> Option<f64> {
        let walls = &self.physics.colliders[self.walls?];
        let chassis = &self.physics.colliders[self.chassis];
        parry2d::query::distance(
            chassis.position(),
            chassis.shape(),
            walls.position(),
            walls.shape(),
        )
        .ok()
        .map(|d| d.distance as f64)
    }

    /// Distance (m) from `from` along the unit vector `dir` to the first wall or post
    /// within `range`: parry ray casts against the parts of the walls'
    /// collider (axis-aligned boxes). The maze is a grid, so the broad
    /// phase walks the cells the ray crosses (Amanatides and Woo) and casts
    /// against the parts that touch each, stopping at the first cell whose
    /// square holds a hit: parts not yet tried touch only cells farther
    /// along. This gives the compound's own answer without its tree search.
    pub fn ray(&self, from: (f64, f64), dir: (f64, f64), range: f64) -> Option<f64> {
        self.walls?;
        let (dx, dy) = dir;
        let ray = Ray::new(v2(from.0, from.1), v2(dx, dy));
        let (w, h) = self.size;
        let (mut cx, mut cy) = (
            (from.0 / CELL_M).floor() as i64,
            (from.1 / CELL_M).floor() as i64,
        );
        // Distance along the ray to the next cell edge in x and y, and
        // between edges.
        let axis = |p: f64, d: f64, c: i64| {
            if d > 0.0 {
                (((c + 1) as f64 * CELL_M - p) / d, CELL_M / d, 1)
            } else if d < 0.0 {
                ((c as f64 * CELL_M - p) / d, -CELL_M / d, -1)
            } else {
                (f64::INFINITY, f64::INFINITY, 0)
            }
        };
        let (mut next_x, step_x, sx) = axis(from.0, dx, cx);
        let (mut next_y, step_y, sy) = axis(from.1, dy, cy);
        let mut best: Option<f64> = None;
        loop {
            if (0..w).contains(&cx) && (0..h).contains(&cy) {
                let limit = best.unwrap_or(range) as Real;
                for &i in &self.cell_parts[(cy * w + cx) as usize] {
                    if let Some(t) = self.parts[i as usize].cast_local_ray(&ray, limit, true) {
                        best = Some(best.map_or(t as f64, |b: f64| b.min(t as f64)));
                    }
                }
            }
            let exit = next_x.min(next_y);
            if best.is_some_and(|b| b <= exit) || exit > range {
                return best;
            }
            if next_x < next_y {
                cx += sx;
                next_x += step_x;
            } else {
                cy += sy;
                next_y += step_y;
            }
        }
    }
}
