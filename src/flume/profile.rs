//! The bed profile in the vertical x-z plane: the upper flume, the lower flume and the plain,
//! each a straight section, and the bed coordinate s measured along the bed from the top of
//! the upper flume (REFERENCE.md section 3).

use crate::scenario::FlumeSpec;

/// A point or direction in the x-z plane, m.
pub type Xz = [f64; 2];

/// One straight section of the bed surface (the top of its base).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Section {
    /// Upstream end of the surface, m.
    pub start: Xz,
    /// Unit direction down the section (along the flow).
    pub tangent: Xz,
    /// Unit normal out of the bed (up).
    pub normal: Xz,
    /// Inclination to the horizontal, rad.
    pub angle: f64,
    /// Length along the bed, m.
    pub length: f64,
    /// Bed coordinate of the start, m.
    pub s0: f64,
}

impl Section {
    fn new(start: Xz, angle: f64, length: f64, s0: f64) -> Self {
        let (sin, cos) = angle.sin_cos();
        Self {
            start,
            tangent: [cos, -sin],
            normal: [sin, cos],
            angle,
            length,
            s0,
        }
    }

    /// The point at distance `u` along the section and `h` above its surface, m.
    pub fn point(&self, u: f64, h: f64) -> Xz {
        [
            self.start[0] + u * self.tangent[0] + h * self.normal[0],
            self.start[1] + u * self.tangent[1] + h * self.normal[1],
        ]
    }

    /// (distance along, height above) of `p` in the section's frame, m.
    fn local(&self, p: Xz) -> (f64, f64) {
        let d = [p[0] - self.start[0], p[1] - self.start[1]];
        (
            d[0] * self.tangent[0] + d[1] * self.tangent[1],
            d[0] * self.normal[0] + d[1] * self.normal[1],
        )
    }
}

/// The three sections, upstream first. The plain's surface is z = 0 from x = 0.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Profile {
    /// Upper flume, lower flume, plain.
    pub sections: [Section; 3],
}

/// Where a point is relative to the bed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BedPosition {
    /// Bed coordinate, m (0 at the top of the upper flume).
    pub s: f64,
    /// Height above the nearest section's surface, m.
    pub h: f64,
    /// Index of that section (0 upper flume, 1 lower flume, 2 plain).
    pub section: usize,
}

impl Profile {
    /// The profile of `spec`.
    pub fn new(spec: &FlumeSpec) -> Self {
        let (a1, l1) = (spec.upstream.angle_deg.to_radians(), spec.upstream.length);
        let (a2, l2) = (
            spec.downstream.angle_deg.to_radians(),
            spec.downstream.length,
        );
        let lower_start = [-l2 * a2.cos(), l2 * a2.sin()];
        let top = [
            lower_start[0] - l1 * a1.cos(),
            lower_start[1] + l1 * a1.sin(),
        ];
        Self {
            sections: [
                Section::new(top, a1, l1, 0.0),
                Section::new(lower_start, a2, l2, l1),
                Section::new([0.0, 0.0], 0.0, spec.plain_length, l1 + l2),
            ],
        }
    }

    /// H_i, the height of the top of the channel above the plain, m (REFERENCE.md section 3:
    /// about 2.0).
    pub fn drop_height(&self) -> f64 {
        self.sections[0].start[1]
    }

    /// The section holding bed coordinate `s` (clamped to the profile).
    pub fn section_at(&self, s: f64) -> &Section {
        self.sections
            .iter()
            .find(|c| s < c.s0 + c.length)
            .unwrap_or(&self.sections[2])
    }

    /// The point at bed coordinate `s` and height `h` above the bed, m.
    pub fn point(&self, s: f64, h: f64) -> Xz {
        let c = self.section_at(s);
        c.point(s - c.s0, h)
    }

    /// Bed coordinate and height of `p`, against the section whose surface segment is
    /// nearest (so a point above a bend belongs to the surface it stands on).
    pub fn locate(&self, p: Xz) -> BedPosition {
        let mut best = (
            f64::INFINITY,
            BedPosition {
                s: 0.0,
                h: 0.0,
                section: 0,
            },
        );
        for (i, c) in self.sections.iter().enumerate() {
            let (u, h) = c.local(p);
            let along = u.clamp(0.0, c.length);
            let distance = (u - along).powi(2) + h * h;
            if distance < best.0 {
                best = (
                    distance,
                    BedPosition {
                        s: c.s0 + u,
                        h,
                        section: i,
                    },
                );
            }
        }
        best.1
    }
}
