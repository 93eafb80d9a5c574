//! The static geometry of a recording: walls, dam posts, roughness spheres and the gate.
//! Boxes are drawn as boxes; an (infinite) plane as the polygon where it cuts the bounds of
//! the scene (every finite wall and every sphere at the start, with a margin).

use crate::geometry::{Domain, Wall, WallShape};
use crate::math::{Quat, Vec3};
use crate::simulation::Simulation;
use rerun::{Color, RecordingStream, RecordingStreamResult};

/// Grey of the base boxes and other walls.
const WALL_COLOUR: [u8; 4] = [150, 150, 150, 110];
/// Grey of the planes (side walls, back wall, end wall), fainter: they close the whole scene.
const PLANE_COLOUR: [u8; 4] = [170, 170, 190, 35];
/// Colour of the dam posts.
const DAM_COLOUR: [u8; 4] = [200, 60, 40, 255];
/// Colour of the gate while it stands.
const GATE_COLOUR: [u8; 4] = [230, 180, 40, 120];
/// Colour of the roughness spheres.
const ROUGHNESS_COLOUR: [u8; 4] = [110, 100, 90, 255];

/// Margin added on every side of the scene's bounds before the planes are cut to them, as a
/// fraction of the largest extent: a plane on the boundary (the floor under the spheres) is
/// drawn.
const SCENE_PAD: f64 = 0.1;

/// The entity path of removable wall `wall`.
pub fn gate_path(wall: usize) -> String {
    format!("world/gate/{wall}")
}

/// A wall as drawn.
enum Drawn {
    /// A box: centre, half extents (m) and rotation (box frame to world).
    Box(Vec3, Vec3, Quat),
    /// A flat convex polygon, vertices in order around it, m.
    Polygon(Vec<Vec3>),
}

fn f32s(v: &Vec3) -> [f32; 3] {
    [v.x as f32, v.y as f32, v.z as f32]
}

fn colour(c: [u8; 4]) -> Color {
    Color::from_unmultiplied_rgba(c[0], c[1], c[2], c[3])
}

/// The polygon where the plane through `point` with unit `normal` cuts the box `[lo, hi]`,
/// vertices in order around it (empty when it misses the box).
fn plane_in_box(point: &Vec3, normal: &Vec3, (lo, hi): (Vec3, Vec3)) -> Vec<Vec3> {
    let corner = |k: usize| {
        Vec3::new(
            if k & 1 == 0 { lo.x } else { hi.x },
            if k & 2 == 0 { lo.y } else { hi.y },
            if k & 4 == 0 { lo.z } else { hi.z },
        )
    };
    let mut cut: Vec<Vec3> = Vec::new();
    for a in 0..8 {
        for bit in [1, 2, 4] {
            let b = a | bit;
            if b == a {
                continue;
            }
            let (pa, pb) = (corner(a), corner(b));
            let (da, db) = ((pa - point).dot(normal), (pb - point).dot(normal));
            if da * db <= 0.0 && da != db {
                let p = pa + (pb - pa) * (da / (da - db));
                if cut.iter().all(|q| (q - p).norm() > 1e-9) {
                    cut.push(p);
                }
            }
        }
    }
    let centre = cut.iter().sum::<Vec3>() / cut.len().max(1) as f64;
    let u = normal
        .cross(&Vec3::x())
        .try_normalize(1e-6)
        .unwrap_or_else(|| normal.cross(&Vec3::y()).normalize());
    let w = normal.cross(&u);
    let angle = |p: &Vec3| (p - centre).dot(&w).atan2((p - centre).dot(&u));
    cut.sort_by(|a, b| angle(a).total_cmp(&angle(b)));
    cut
}

/// How `wall` is drawn in a scene of `bounds`; `None` for a sphere.
fn drawn(wall: &Wall, bounds: (Vec3, Vec3)) -> Option<Drawn> {
    match &wall.shape {
        WallShape::Plane { point, normal } => {
            Some(Drawn::Polygon(plane_in_box(point, normal, bounds)))
        }
        WallShape::Cuboid {
            center,
            rotation,
            half_extents,
        } => Some(Drawn::Box(*center, *half_extents, *rotation)),
        WallShape::Sphere { .. } => None,
    }
}

/// Logs `shapes` at `path` in colour `c`, as static or at the current time: their boxes
/// as `Boxes3D` and their polygons as one `Mesh3D` at `path/planes`.
fn log_drawn(
    stream: &RecordingStream,
    path: &str,
    shapes: &[Drawn],
    c: [u8; 4],
    timeless: bool,
) -> RecordingStreamResult<()> {
    let log = |p: &str, a: &dyn rerun::AsComponents| {
        if timeless {
            stream.log_static(p, a)
        } else {
            stream.log(p, a)
        }
    };
    let boxes: Vec<(&Vec3, &Vec3, &Quat)> = shapes
        .iter()
        .filter_map(|s| match s {
            Drawn::Box(c, h, q) => Some((c, h, q)),
            Drawn::Polygon(_) => None,
        })
        .collect();
    if !boxes.is_empty() {
        log(
            path,
            &rerun::Boxes3D::from_centers_and_half_sizes(
                boxes.iter().map(|b| f32s(b.0)),
                boxes.iter().map(|b| f32s(b.1)),
            )
            .with_quaternions(boxes.iter().map(|b| {
                let q = b.2.quaternion();
                rerun::Quaternion::from_xyzw([q.i as f32, q.j as f32, q.k as f32, q.w as f32])
            }))
            .with_colors([colour(c)])
            .with_fill_mode(rerun::FillMode::Solid),
        )?;
    }
    let (mut vertices, mut triangles) = (Vec::new(), Vec::new());
    for s in shapes {
        if let Drawn::Polygon(p) = s {
            let first = vertices.len() as u32;
            vertices.extend(p.iter().map(f32s));
            triangles.extend((2..p.len() as u32).map(|k| [first, first + k - 1, first + k]));
        }
    }
    if !triangles.is_empty() {
        log(
            &format!("{path}/planes"),
            &rerun::Mesh3D::new(vertices)
                .with_triangle_indices(triangles)
                .with_albedo_factor(colour(c).0),
        )?;
    }
    Ok(())
}

/// Logs the walls of `sim` (the `posts` among them as the dam) once as static, and each wall
/// with a removal time as a gate at the current time; returns the gates' wall indices.
pub fn log_static(
    stream: &RecordingStream,
    sim: &Simulation,
    posts: &[usize],
) -> RecordingStreamResult<Vec<usize>> {
    stream.log_static("world", &rerun::ViewCoordinates::RIGHT_HAND_Z_UP())?;
    let scene = Domain::around(&sim.walls, &sim.spheres.position, &sim.spheres.radius, 0.0);
    let scene = scene.padded(SCENE_PAD * (scene.max - scene.min).max());
    let bounds = (scene.min, scene.max);
    let (mut walls, mut dam, mut gates) = (Vec::new(), Vec::new(), Vec::new());
    let (mut centres, mut radii) = (Vec::new(), Vec::new());
    for (i, w) in sim.walls.iter().enumerate() {
        match drawn(w, bounds) {
            None => {
                if let WallShape::Sphere { center, radius } = &w.shape {
                    centres.push(f32s(center));
                    radii.push(*radius as f32);
                }
            }
            Some(d) if w.remove_at.is_some() => {
                log_drawn(stream, &gate_path(i), &[d], GATE_COLOUR, false)?;
                gates.push(i);
            }
            Some(d) if posts.contains(&i) => dam.push(d),
            Some(d) => walls.push(d),
        }
    }
    let (planes, boxes): (Vec<Drawn>, Vec<Drawn>) = walls
        .into_iter()
        .partition(|d| matches!(d, Drawn::Polygon(_)));
    log_drawn(stream, "world/walls", &boxes, WALL_COLOUR, true)?;
    log_drawn(stream, "world/walls", &planes, PLANE_COLOUR, true)?;
    log_drawn(stream, "world/dam", &dam, DAM_COLOUR, true)?;
    if !centres.is_empty() {
        stream.log_static(
            "world/roughness",
            &rerun::Points3D::new(centres)
                .with_radii(radii)
                .with_colors([colour(ROUGHNESS_COLOUR)]),
        )?;
    }
    let radii: Vec<f32> = sim
        .scenario_spheres()
        .radius
        .iter()
        .map(|&r| r as f32)
        .collect();
    stream.log_static(
        "world/particles",
        &rerun::Points3D::update_fields().with_radii(radii),
    )?;
    Ok(gates)
}
