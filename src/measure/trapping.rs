//! Trapping efficiency (REFERENCE.md section 4): the mass upstream of the dam's upstream face
//! over the total mass, and how the rest went past: through the slits (below the top of the
//! posts) or over them; a body frozen where it left the domain counts as escaped (issue 7),
//! so T + through + over + escaped = 1.

use crate::flume::BedPosition;
use serde::{Deserialize, Serialize};

/// How a body last crossed the dam's upstream face.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
enum Side {
    Upstream,
    ThroughSlits,
    Overtopped,
    Escaped,
}

/// Follows every body across the dam's upstream face.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Trapping {
    face_s: f64,
    height: f64,
    side: Vec<Side>,
}

/// Mass fractions at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TrappingFractions {
    /// T: mass upstream of the dam's upstream face / total mass.
    pub trapping_efficiency: f64,
    /// Mass downstream that crossed the face with its centre below the top of the posts /
    /// total mass.
    pub passed_through_slits: f64,
    /// Mass downstream that crossed the face with its centre above the top of the posts /
    /// total mass.
    pub overtopped: f64,
    /// Mass that left the domain / total mass.
    pub escaped: f64,
}

impl Trapping {
    /// `n` bodies, all upstream of the face at bed coordinate `face_s` of posts `height`
    /// high (m; infinite where no dam is built: everything that passes counts as through).
    pub fn new(n: usize, face_s: f64, height: f64) -> Self {
        Self {
            face_s,
            height,
            side: vec![Side::Upstream; n],
        }
    }

    /// Books the crossings since the last call from the bodies' bed positions and which
    /// of them are `frozen` where they left the domain.
    pub fn update(&mut self, beds: &[BedPosition], frozen: &[bool]) {
        for ((side, b), &escaped) in self.side.iter_mut().zip(beds).zip(frozen) {
            let upstream = b.s < self.face_s;
            *side = match (*side, upstream) {
                _ if escaped => Side::Escaped,
                (_, true) => Side::Upstream,
                (Side::Upstream, false) if b.h >= self.height => Side::Overtopped,
                (Side::Upstream, false) => Side::ThroughSlits,
                (kept, false) => kept,
            };
        }
    }

    /// The mass upstream, through the slits, over the posts and escaped (kg), bodies
    /// weighing `mass` (kg).
    pub fn masses(&self, mass: &[f64]) -> [f64; 4] {
        let mut by = [0.0; 4];
        for (side, m) in self.side.iter().zip(mass) {
            by[*side as usize] += m;
        }
        by
    }

    /// The fractions of total mass, bodies weighing `mass` (kg).
    pub fn fractions(&self, mass: &[f64]) -> TrappingFractions {
        let by = self.masses(mass);
        let total: f64 = by.iter().sum();
        TrappingFractions {
            trapping_efficiency: by[0] / total,
            passed_through_slits: by[1] / total,
            overtopped: by[2] / total,
            escaped: by[3] / total,
        }
    }

    /// True for the bodies downstream of the face.
    pub fn passed(&self) -> impl Iterator<Item = bool> + '_ {
        self.side
            .iter()
            .map(|s| matches!(s, Side::ThroughSlits | Side::Overtopped))
    }
}
