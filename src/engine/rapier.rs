//! Rapier, the model of record for bodies and shapes.
//!
//! Every sphere and clump is a Rapier dynamic body with a collider (a ball, or a compound of
//! two balls for a clump) and every wall a fixed collider. Mass, principal inertia and the
//! constituent spheres of the flat step state come from Rapier's own density-based mass
//! properties (for a compound, the plain sum of its balls: REFERENCE.md section 2). Rapier's
//! constraint solver is never run: contacts are slitflow's own ([`crate::contact`]). The Rapier
//! bodies are brought up to date with [`RapierModel::sync`] whenever something reads them.

use crate::body::{BodySet, BodyTemplate, SphereSet};
use crate::math::{from_glam, quat_from_glam, quat_to_glam, to_glam, Quat, Vec3};
use crate::scenario::WallSpec;
use parry3d_f64::mass_properties::MassProperties;
use parry3d_f64::math::Pose;
use rapier3d_f64::prelude::{
    ColliderBuilder, ColliderSet, RigidBodyBuilder, RigidBodyHandle, RigidBodySet, SharedShape,
};

/// The Rapier sets of a run and the handle of each body, in body order.
pub struct RapierModel {
    /// Rigid bodies, one per slitflow body.
    pub bodies: RigidBodySet,
    /// Colliders of the bodies and of the walls.
    pub colliders: ColliderSet,
    /// The Rapier handle of body `i`.
    pub handles: Vec<RigidBodyHandle>,
}

impl RapierModel {
    /// Creates a Rapier body and collider for every template and a fixed collider for every
    /// wall.
    pub fn build(templates: &[BodyTemplate], walls: &[WallSpec]) -> Self {
        let mut bodies = RigidBodySet::new();
        let mut colliders = ColliderSet::new();
        let mut handles = Vec::with_capacity(templates.len());
        for t in templates {
            let pose = Pose::from_parts(to_glam(&t.position), quat_to_glam(&t.orientation));
            let rb = RigidBodyBuilder::dynamic()
                .pose(pose)
                .linvel(to_glam(&t.velocity))
                .angvel(to_glam(&t.angular_velocity))
                .build();
            let handle = bodies.insert(rb);
            let g = t.shape;
            let collider = if g.is_sphere() {
                ColliderBuilder::ball(g.sphere_radius())
            } else {
                let half = to_glam(&Vec3::new(g.spacing() / 2.0, 0.0, 0.0));
                let ball = SharedShape::ball(g.sphere_radius());
                ColliderBuilder::compound(vec![
                    (Pose::from_translation(half), ball.clone()),
                    (Pose::from_translation(-half), ball),
                ])
            };
            colliders.insert_with_parent(
                collider.density(g.sphere_density()).build(),
                handle,
                &mut bodies,
            );
            bodies[handle].recompute_mass_properties_from_colliders(&colliders);
            handles.push(handle);
        }
        for w in walls {
            colliders.insert(wall_collider(w));
        }
        Self {
            bodies,
            colliders,
            handles,
        }
    }

    /// The flat step state: mass, principal inertia and frame, centre of mass and each
    /// collider ball as a constituent sphere (offset in the principal frame) read off the
    /// Rapier bodies; pose and motion as the templates gave them to Rapier (which keeps its
    /// own renormalised copy of the rotation).
    pub fn flat_state(&self, templates: &[BodyTemplate]) -> (BodySet, SphereSet) {
        let mut set = BodySet::with_capacity(templates.len());
        let mut spheres = SphereSet::default();
        for (i, (t, &h)) in templates.iter().zip(&self.handles).enumerate() {
            let rb = &self.bodies[h];
            let mp = rb.mass_properties().local_mprops;
            let (principal, inertia) = principal_frame(&mp);
            let com_local = from_glam(mp.local_com);
            set.push(
                t.position + t.orientation * com_local,
                t.velocity,
                t.orientation * principal,
                t.angular_velocity,
                mp.mass(),
                inertia,
            );
            for &ch in rb.colliders() {
                let shape = self.colliders[ch].shape();
                let mut add_ball = |local: Vec3, radius: f64| {
                    let offset = principal.inverse() * (local - com_local);
                    spheres.push(i as u32, offset, radius, t.material);
                };
                if let Some(ball) = shape.as_ball() {
                    add_ball(Vec3::zeros(), ball.radius);
                } else if let Some(compound) = shape.as_compound() {
                    for (pose, sub) in compound.shapes() {
                        let ball = sub.as_ball().expect("clumps are compounds of balls");
                        add_ball(from_glam(pose.translation), ball.radius);
                    }
                }
            }
        }
        spheres.update_positions(&set, &[]);
        (set, spheres)
    }

    /// Writes the flat state back to the Rapier bodies (poses and velocities).
    pub fn sync(&mut self, state: &BodySet) {
        for (i, &h) in self.handles.iter().enumerate() {
            let rb = &mut self.bodies[h];
            let mp = rb.mass_properties().local_mprops;
            let (principal, _) = principal_frame(&mp);
            let rotation: Quat = state.orientation[i] * principal.inverse();
            let origin = state.position[i] - rotation * from_glam(mp.local_com);
            rb.set_position(
                Pose::from_parts(to_glam(&origin), quat_to_glam(&rotation)),
                false,
            );
            rb.set_linvel(to_glam(&state.velocity[i]), false);
            rb.set_angvel(to_glam(&state.angular_velocity[i]), false);
        }
    }
}

/// The principal frame (body frame to principal frame) and moments of Rapier's mass
/// properties. When the principal axes are the body's own axes up to order and sign, as for
/// every sphere and clump built here, the frame is the identity and the moments are taken in
/// body-axis order, so that the two engines describe a body the same way.
fn principal_frame(mp: &MassProperties) -> (Quat, Vec3) {
    let frame = quat_from_glam(mp.principal_inertia_local_frame);
    let moments = from_glam(mp.principal_inertia());
    let m = frame.to_rotation_matrix().into_inner();
    let axis_aligned = m
        .iter()
        .all(|&c| c.abs() < 1e-12 || (c.abs() - 1.0).abs() < 1e-12);
    if !axis_aligned {
        return (frame, moments);
    }
    let along = |i: usize| {
        (0..3)
            .find(|&j| m[(i, j)].abs() > 0.5)
            .expect("a permutation")
    };
    (Quat::identity(), Vec3::from_fn(|i, _| moments[along(i)]))
}

/// The fixed Rapier collider of a wall.
fn wall_collider(w: &WallSpec) -> rapier3d_f64::prelude::Collider {
    let arr = |a: &[f64; 3]| Vec3::new(a[0], a[1], a[2]);
    match w {
        WallSpec::Plane { point, normal, .. } => {
            let n = arr(normal).normalize();
            ColliderBuilder::halfspace(rapier3d_f64::na::Unit::new_unchecked(to_glam(&n)))
                .translation(to_glam(&arr(point)))
                .build()
        }
        WallSpec::Box {
            center,
            half_extents,
            rotation,
            ..
        } => {
            let q = Quat::from_scaled_axis(arr(rotation));
            ColliderBuilder::cuboid(half_extents[0], half_extents[1], half_extents[2])
                .position(Pose::from_parts(to_glam(&arr(center)), quat_to_glam(&q)))
                .build()
        }
        WallSpec::Sphere { center, radius, .. } => ColliderBuilder::ball(*radius)
            .translation(to_glam(&arr(center)))
            .build(),
    }
}
