//! A run recorded to MCAP: chunked, zstd-compressed, with a summary and
//! message indexes; log time is simulated time (ns from the start key).
//!
//! Every channel but one uses a Foxglove well-known schema, protobuf
//! encoded, so that Foxglove and the Rerun viewer's MCAP loader both read
//! them without plugins. `/drive` (step rates, rim speeds, slip and
//! acceleration over μ·g, one number each for plotting) is a flat protobuf
//! message whose schema the file carries.
//!
//! | topic | schema | when |
//! |---|---|---|
//! | `/maze` | `foxglove.SceneUpdate` | once: walls and posts |
//! | `/mouse/pose` | `foxglove.PoseInFrame` | 100 Hz: true pose |
//! | `/firmware/pose` | `foxglove.PoseInFrame` | 100 Hz: the pose the firmware believes |
//! | `/tf` | `foxglove.FrameTransform` | 100 Hz: `maze` → `mouse` |
//! | `/mouse/outline` | `foxglove.SceneUpdate` | once: the chassis, in frame `mouse` |
//! | `/wheels` | `foxglove.JointStates` | 100 Hz: wheel angles and speeds |
//! | `/drive` | `mousetwin.Drive` | 100 Hz |
//! | `/ir` | `foxglove.SceneUpdate` | 100 Hz: the five rays, hit points, levels |
//! | `/firmware/wall_map` | `foxglove.Grid` | on change: wall and known bits per cell |
//! | `/firmware/walls` | `foxglove.SceneUpdate` | on change: the known walls |
//! | `/firmware/step_map` | `foxglove.Grid` | on change: steps per cell (u16) |
//! | `/events` | `foxglove.Log` | run start, goal, contact, lost steps, end |

use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use anyhow::{Context, anyhow};
use firmware_core::{Cell, Maze, StepMap};
use foxglove::Encode;
use foxglove::messages as fg;

use crate::log::record::{Event, Frame, Level, Recorder, RunInfo, known_wall_segments, level_rgb};
use crate::mms::annotations::{Annotations, mouse_wall_segments, rgb};
use crate::physics::world::{CELL_M, Pose, WALL_M};

/// Step rates, rim speeds, slip and accelerations at one frame: the
/// numbers a plot wants, flat.
#[derive(Encode)]
struct Drive {
    left_step_rate: f64,
    right_step_rate: f64,
    left_rim_m_s: f64,
    right_rim_m_s: f64,
    left_slip_m_s: f64,
    right_slip_m_s: f64,
    lateral_mu_g: f64,
    forward_mu_g: f64,
}

/// The channels, in the order they are registered.
#[derive(Clone, Copy, PartialEq)]
enum Topic {
    Maze,
    Pose,
    Believed,
    Tf,
    Outline,
    Wheels,
    Drive,
    Ir,
    WallMap,
    Walls,
    StepMap,
    Events,
    Annotations,
}

/// An MCAP log being written.
pub struct McapLog {
    path: PathBuf,
    writer: Option<mcap::Writer<BufWriter<File>>>,
    channels: Vec<u16>,
    sequence: u32,
    buffer: Vec<u8>,
    /// The believed pose last written: it changes only at the firmware's
    /// decisions, so it is written only then.
    believed: Option<(f64, f64, f64)>,
    /// The per-frame messages, refilled each frame.
    messages: FrameMessages,
    error: Option<anyhow::Error>,
}

/// The messages of a frame, kept from one frame to the next: their names
/// and frame ids are set once, their numbers refilled.
struct FrameMessages {
    pose: fg::PoseInFrame,
    tf: fg::FrameTransform,
    wheels: fg::JointStates,
    ir: fg::SceneUpdate,
}

impl Default for FrameMessages {
    fn default() -> FrameMessages {
        FrameMessages {
            pose: fg::PoseInFrame {
                frame_id: "maze".into(),
                ..Default::default()
            },
            tf: fg::FrameTransform {
                parent_frame_id: "maze".into(),
                child_frame_id: "mouse".into(),
                ..Default::default()
            },
            wheels: fg::JointStates {
                joints: ["left_wheel", "right_wheel"]
                    .map(|name| fg::JointState {
                        name: name.into(),
                        ..Default::default()
                    })
                    .to_vec(),
                ..Default::default()
            },
            ir: fg::SceneUpdate {
                entities: vec![entity(0.0, "maze", "ir")],
                ..Default::default()
            },
        }
    }
}

/// Refills the IR scene with a frame's rays (coloured by level), their
/// hit points, and the codes by sensor (the keys set by `begin`).
fn fill_ir(scene: &mut fg::SceneUpdate, f: &Frame) {
    use std::fmt::Write;
    let ir = &mut scene.entities[0];
    ir.timestamp = stamp(f.t_s);
    ir.lines
        .resize_with(f.ir.len(), || line_list(&[[(0.0, 0.0); 2]], 0.001, None));
    ir.spheres.clear();
    for (k, reading) in f.ir.iter().enumerate() {
        let (x0, y0) = reading.from;
        let reach = reading.hit.unwrap_or(reading.range);
        let (s, c) = reading.angle.sin_cos();
        let end = (x0 + c * reach, y0 + s * reach);
        let (r, g, b) = level_rgb(reading.code);
        let line = &mut ir.lines[k];
        line.points.clear();
        line.points.extend([p3(x0, y0), p3(end.0, end.1)]);
        line.color = rgba(r, g, b, 1.0);
        if reading.hit.is_some() {
            ir.spheres.push(fg::SpherePrimitive {
                pose: at(end.0, end.1),
                size: v3(0.006, 0.006, 0.006),
                color: rgba(r, g, b, 1.0),
            });
        }
        if let Some(kv) = ir.metadata.get_mut(k) {
            kv.value.clear();
            let _ = write!(kv.value, "{}", reading.code);
        }
    }
}

fn ns(t_s: f64) -> u64 {
    (t_s * 1e9).round().max(0.0) as u64
}

fn stamp(t_s: f64) -> Option<fg::Timestamp> {
    let n = ns(t_s);
    Some(fg::Timestamp::new(
        (n / 1_000_000_000) as u32,
        (n % 1_000_000_000) as u32,
    ))
}

fn v3(x: f64, y: f64, z: f64) -> Option<fg::Vector3> {
    Some(fg::Vector3 { x, y, z })
}

fn p3(x: f64, y: f64) -> fg::Point3 {
    fg::Point3 { x, y, z: 0.0 }
}

fn yaw(heading: f64) -> Option<fg::Quaternion> {
    let (s, c) = (heading / 2.0).sin_cos();
    Some(fg::Quaternion {
        x: 0.0,
        y: 0.0,
        z: s,
        w: c,
    })
}

fn pose(p: Pose) -> Option<fg::Pose> {
    Some(fg::Pose {
        position: v3(p.x, p.y, 0.0),
        orientation: yaw(p.heading),
    })
}

fn at(x: f64, y: f64) -> Option<fg::Pose> {
    pose(Pose { x, y, heading: 0.0 })
}

fn rgba(r: f64, g: f64, b: f64, a: f64) -> Option<fg::Color> {
    Some(fg::Color { r, g, b, a })
}

fn entity(t_s: f64, frame: &str, id: &str) -> fg::SceneEntity {
    fg::SceneEntity {
        timestamp: stamp(t_s),
        frame_id: frame.into(),
        id: id.into(),
        ..Default::default()
    }
}

fn line_list(
    segments: &[[(f64, f64); 2]],
    thickness: f64,
    color: Option<fg::Color>,
) -> fg::LinePrimitive {
    fg::LinePrimitive {
        r#type: fg::line_primitive::Type::LineList as i32,
        pose: at(0.0, 0.0),
        thickness,
        points: segments
            .iter()
            .flat_map(|s| s.map(|(x, y)| p3(x, y)))
            .collect(),
        color,
        ..Default::default()
    }
}

/// The bytes of the wall-map grid: per cell, row-major from the south-west
/// corner, the firmware's wall byte (the thesis' table 3.4: a set bit is
/// an open side, unknown sides read as walls) then its known-side mask;
/// bit 0 north, 1 east, 2 south, 3 west ([`Maze::wall_byte`],
/// [`Maze::known_mask`]).
pub fn wall_map_bytes(maze: &Maze) -> Vec<u8> {
    let mut data = Vec::with_capacity(maze.width() * maze.height() * 2);
    for y in 0..maze.height() {
        for x in 0..maze.width() {
            let c = Cell::new(x as u8, y as u8);
            data.extend([maze.wall_byte(c), maze.known_mask(c)]);
        }
    }
    data
}

fn field(
    name: &str,
    offset: u32,
    t: fg::packed_element_field::NumericType,
) -> fg::PackedElementField {
    fg::PackedElementField {
        name: name.into(),
        offset,
        r#type: t as i32,
    }
}

fn grid(
    t_s: f64,
    maze: &Maze,
    cell_stride: u32,
    fields: Vec<fg::PackedElementField>,
    data: Vec<u8>,
) -> fg::Grid {
    fg::Grid {
        timestamp: stamp(t_s),
        frame_id: "maze".into(),
        pose: at(0.0, 0.0),
        column_count: maze.width() as u32,
        cell_size: Some(fg::Vector2 {
            x: CELL_M,
            y: CELL_M,
        }),
        row_stride: cell_stride * maze.width() as u32,
        cell_stride,
        fields,
        data: data.into(),
    }
}

impl McapLog {
    /// Creates `path` and starts the log.
    pub fn create(path: &Path) -> anyhow::Result<McapLog> {
        let file =
            File::create(path).with_context(|| format!("{}: cannot create", path.display()))?;
        let writer = mcap::WriteOptions::new()
            .compression(Some(mcap::Compression::Lz4))
            .create(BufWriter::new(file))
            .with_context(|| format!("{}: cannot start the MCAP file", path.display()))?;
        Ok(McapLog {
            path: path.to_owned(),
            writer: Some(writer),
            channels: Vec::new(),
            sequence: 0,
            buffer: Vec::new(),
            believed: None,
            messages: FrameMessages::default(),
            error: None,
        })
    }

    fn fail(&mut self, e: impl Into<anyhow::Error>) {
        if self.error.is_none() {
            self.error = Some(
                e.into()
                    .context(format!("{}: writing", self.path.display())),
            );
        }
    }

    fn channel<M: Encode>(&mut self, topic: &str) -> anyhow::Result<u16> {
        let w = self
            .writer
            .as_mut()
            .ok_or_else(|| anyhow!("the log is finished"))?;
        let schema = M::get_schema().ok_or_else(|| anyhow!("{topic}: no schema"))?;
        let id = w.add_schema(&schema.name, &schema.encoding, &schema.data)?;
        Ok(w.add_channel(id, topic, &M::get_message_encoding(), &BTreeMap::new())?)
    }

    fn write<M: Encode>(&mut self, topic: Topic, t_s: f64, message: &M) {
        let Some(&channel_id) = self.channels.get(topic as usize) else {
            return;
        };
        self.buffer.clear();
        if let Err(e) = message.encode(&mut self.buffer) {
            return self.fail(anyhow!("encoding: {e}"));
        }
        self.sequence += 1;
        let header = mcap::records::MessageHeader {
            channel_id,
            sequence: self.sequence,
            log_time: ns(t_s),
            publish_time: ns(t_s),
        };
        if let Some(w) = self.writer.as_mut()
            && let Err(e) = w.write_to_known_channel(&header, &self.buffer)
        {
            self.fail(e);
        }
    }

    fn open(&mut self, info: &RunInfo) -> anyhow::Result<()> {
        let metadata = mcap::records::Metadata {
            name: "mousetwin".into(),
            metadata: BTreeMap::from([
                ("scene".into(), info.scene.clone()),
                ("robot".into(), info.robot.clone()),
                ("maze".into(), info.maze.clone()),
                ("seed".into(), info.seed.to_string()),
                ("version".into(), env!("CARGO_PKG_VERSION").into()),
            ]),
        };
        self.writer
            .as_mut()
            .ok_or_else(|| anyhow!("the log is finished"))?
            .write_metadata(&metadata)?;
        self.channels = vec![
            self.channel::<fg::SceneUpdate>("/maze")?,
            self.channel::<fg::PoseInFrame>("/mouse/pose")?,
            self.channel::<fg::PoseInFrame>("/firmware/pose")?,
            self.channel::<fg::FrameTransform>("/tf")?,
            self.channel::<fg::SceneUpdate>("/mouse/outline")?,
            self.channel::<fg::JointStates>("/wheels")?,
            self.channel::<Drive>("/drive")?,
            self.channel::<fg::SceneUpdate>("/ir")?,
            self.channel::<fg::Grid>("/firmware/wall_map")?,
            self.channel::<fg::SceneUpdate>("/firmware/walls")?,
            self.channel::<fg::Grid>("/firmware/step_map")?,
            self.channel::<fg::Log>("/events")?,
            self.channel::<fg::SceneUpdate>("/mouse/annotations")?,
        ];
        Ok(())
    }
}

impl Recorder for McapLog {
    fn begin(&mut self, info: &RunInfo) {
        // The IR codes' keys: the robot file's sensor names.
        self.messages.ir.entities[0].metadata = (0..5)
            .map(|k| fg::KeyValuePair {
                key: info
                    .sensors
                    .get(k)
                    .cloned()
                    .unwrap_or_else(|| format!("U{}", k + 1)),
                value: String::new(),
            })
            .collect();
        if let Err(e) = self.open(info) {
            return self.fail(e);
        }
        let mut walls = entity(0.0, "maze", "walls");
        walls.cubes = info
            .walls
            .iter()
            .map(|&(x, y, hx, hy)| fg::CubePrimitive {
                pose: at(x, y),
                size: v3(2.0 * hx, 2.0 * hy, 0.05),
                color: rgba(0.75, 0.75, 0.75, 1.0),
            })
            .collect();
        walls.metadata = vec![fg::KeyValuePair {
            key: "size".into(),
            value: format!("{}x{}", info.size.0, info.size.1),
        }];
        self.write(
            Topic::Maze,
            0.0,
            &fg::SceneUpdate {
                entities: vec![walls],
                ..Default::default()
            },
        );
        let mut outline = entity(0.0, "mouse", "chassis");
        outline.frame_locked = true;
        outline.lines = vec![fg::LinePrimitive {
            r#type: fg::line_primitive::Type::LineLoop as i32,
            pose: at(0.0, 0.0),
            thickness: 0.002,
            points: info.outline.iter().map(|&(x, y)| p3(x, y)).collect(),
            color: rgba(0.1, 0.4, 1.0, 1.0),
            ..Default::default()
        }];
        self.write(
            Topic::Outline,
            0.0,
            &fg::SceneUpdate {
                entities: vec![outline],
                ..Default::default()
            },
        );
    }

    fn frame(&mut self, f: &Frame) {
        let t = f.t_s;
        let b = f.believed;
        let believed_changed = self.believed != Some((b.x, b.y, b.heading));
        self.believed = Some((b.x, b.y, b.heading));
        // The frame's messages are kept and refilled: no allocation a frame.
        let mut m = std::mem::take(&mut self.messages);
        m.pose.timestamp = stamp(t);
        m.pose.pose = pose(f.pose);
        self.write(Topic::Pose, t, &m.pose);
        if believed_changed {
            m.pose.pose = pose(f.believed);
            self.write(Topic::Believed, t, &m.pose);
        }
        m.tf.timestamp = stamp(t);
        m.tf.translation = v3(f.pose.x, f.pose.y, 0.0);
        m.tf.rotation = yaw(f.pose.heading);
        self.write(Topic::Tf, t, &m.tf);
        m.wheels.timestamp = stamp(t);
        for (joint, w) in m.wheels.joints.iter_mut().zip(&f.wheels) {
            joint.position = Some(w.angle_rad);
            joint.velocity = Some(w.speed_rad_s);
        }
        self.write(Topic::Wheels, t, &m.wheels);
        let [l, r] = f.wheels;
        self.write(
            Topic::Drive,
            t,
            &Drive {
                left_step_rate: l.step_rate,
                right_step_rate: r.step_rate,
                left_rim_m_s: l.rim_m_s,
                right_rim_m_s: r.rim_m_s,
                left_slip_m_s: l.slip_m_s,
                right_slip_m_s: r.slip_m_s,
                lateral_mu_g: f.lateral_mu_g,
                forward_mu_g: f.forward_mu_g,
            },
        );
        fill_ir(&mut m.ir, f);
        self.write(Topic::Ir, t, &m.ir);
        self.messages = m;
    }

    fn walls(&mut self, t_s: f64, maze: &Maze) {
        use fg::packed_element_field::NumericType::Uint8;
        let data = wall_map_bytes(maze);
        let fields = vec![field("walls", 0, Uint8), field("known", 1, Uint8)];
        self.write(Topic::WallMap, t_s, &grid(t_s, maze, 2, fields, data));
        let mut known = entity(t_s, "maze", "known_walls");
        known.lines = vec![line_list(
            &known_wall_segments(maze, CELL_M),
            WALL_M / 2.0,
            rgba(0.85, 0.1, 0.1, 1.0),
        )];
        self.write(
            Topic::Walls,
            t_s,
            &fg::SceneUpdate {
                entities: vec![known],
                ..Default::default()
            },
        );
    }

    fn steps(&mut self, t_s: f64, maze: &Maze, map: &StepMap) {
        use fg::packed_element_field::NumericType::Uint16;
        let mut data = Vec::with_capacity(maze.width() * maze.height() * 2);
        for y in 0..maze.height() {
            for x in 0..maze.width() {
                data.extend(map.get(Cell::new(x as u8, y as u8)).to_le_bytes());
            }
        }
        let message = grid(t_s, maze, 2, vec![field("steps", 0, Uint16)], data);
        self.write(Topic::StepMap, t_s, &message);
    }

    fn event(&mut self, t_s: f64, event: &Event) {
        let (level, message) = event.describe();
        let level = match level {
            Level::Info => fg::log::Level::Info,
            Level::Warning => fg::log::Level::Warning,
            Level::Error => fg::log::Level::Error,
        };
        self.write(
            Topic::Events,
            t_s,
            &fg::Log {
                timestamp: stamp(t_s),
                level: level as i32,
                message,
                name: "mousetwin".into(),
                ..Default::default()
            },
        );
    }

    fn annotations(&mut self, t_s: f64, notes: &Annotations) {
        let mut view = entity(t_s, "maze", "annotations");
        let cell = |x: i32, y: i32| ((x as f64 + 0.5) * CELL_M, (y as f64 + 0.5) * CELL_M);
        view.cubes = notes
            .colors
            .iter()
            .map(|(&(x, y), &c)| {
                let [r, g, b] = rgb(c).map(|v| v as f64 / 255.0);
                let (cx, cy) = cell(x, y);
                fg::CubePrimitive {
                    pose: at(cx, cy),
                    size: v3(CELL_M * 0.8, CELL_M * 0.8, 0.002),
                    color: rgba(r, g, b, 0.4),
                }
            })
            .collect();
        view.texts = notes
            .texts
            .iter()
            .map(|(&(x, y), text)| {
                let (cx, cy) = cell(x, y);
                fg::TextPrimitive {
                    pose: at(cx, cy),
                    billboard: true,
                    font_size: 12.0,
                    scale_invariant: true,
                    color: rgba(0.1, 0.1, 0.1, 1.0),
                    text: text.clone(),
                }
            })
            .collect();
        view.lines = vec![line_list(
            &mouse_wall_segments(notes),
            WALL_M / 3.0,
            rgba(0.55, 0.15, 0.67, 1.0),
        )];
        self.write(
            Topic::Annotations,
            t_s,
            &fg::SceneUpdate {
                entities: vec![view],
                ..Default::default()
            },
        );
    }

    fn finish(&mut self) -> anyhow::Result<()> {
        if let Some(mut w) = self.writer.take() {
            match w.finish() {
                Ok(_) => {
                    if let Err(e) = w.into_inner().flush() {
                        self.fail(e);
                    }
                }
                Err(e) => self.fail(e),
            }
        }
        self.error.take().map_or(Ok(()), Err)
    }
}
