//! Energy ledger: potential, kinetic and elastic energy at an instant, and the cumulative
//! losses to damping and friction, split into particle-particle and particle-channel
//! contacts (paper Eq. 8-12; REFERENCE.md section 4). Walls of every kind count as channel.

use serde::{Deserialize, Serialize};

/// Losses of the contacts over one step, J, and how many touch.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct StepEnergy {
    /// Damping loss of particle-particle contacts over the last step (paper Eq. 11).
    pub damping_pp: f64,
    /// Damping loss of particle-channel contacts over the last step (paper Eq. 11).
    pub damping_pc: f64,
    /// Friction loss of particle-particle contacts over the last step (paper Eq. 12).
    pub friction_pp: f64,
    /// Friction loss of particle-channel contacts over the last step (paper Eq. 12).
    pub friction_pc: f64,
    /// Number of touching contacts.
    pub contacts: usize,
}

/// One row of the energy time series, J (and the dimensionless closure error).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct EnergySample {
    /// Step number.
    pub step: u64,
    /// Simulated time, s.
    pub time: f64,
    /// Potential energy E_p (paper Eq. 8).
    pub potential: f64,
    /// Kinetic energy E_k, translation and rotation (paper Eq. 9).
    pub kinetic: f64,
    /// Elastic energy E_s (paper Eq. 10).
    pub elastic: f64,
    /// Cumulative damping loss, particle-particle, E_d^p (paper Eq. 11).
    pub damping_pp: f64,
    /// Cumulative damping loss, particle-channel, E_d^c (paper Eq. 11).
    pub damping_pc: f64,
    /// Cumulative friction loss, particle-particle, E_f^p (paper Eq. 12).
    pub friction_pp: f64,
    /// Cumulative friction loss, particle-channel, E_f^c (paper Eq. 12).
    pub friction_pc: f64,
    /// Kinetic energy carried out of the domain by escaped bodies (frozen where they left;
    /// their potential energy stays in E_p), issue 7.
    pub escaped: f64,
    /// (E_0 - E_p - E_k - E_s - E_d - E_f - E_escaped) / E_0.
    pub closure_error: f64,
    /// Touching contacts.
    pub contacts: usize,
}

impl EnergySample {
    /// Every energy term as a fraction of `e0`.
    pub fn fractions(&self, e0: f64) -> EnergySample {
        EnergySample {
            potential: self.potential / e0,
            kinetic: self.kinetic / e0,
            elastic: self.elastic / e0,
            damping_pp: self.damping_pp / e0,
            damping_pc: self.damping_pc / e0,
            friction_pp: self.friction_pp / e0,
            friction_pc: self.friction_pc / e0,
            escaped: self.escaped / e0,
            ..*self
        }
    }

    /// Sum of every term, J: the total the closure error compares with E_0.
    pub fn total(&self) -> f64 {
        self.potential
            + self.kinetic
            + self.elastic
            + self.damping_pp
            + self.damping_pc
            + self.friction_pp
            + self.friction_pc
            + self.escaped
    }
}

/// Cumulative losses and the initial energy E_0.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct EnergyLedger {
    /// Initial total energy E_0, J: the total of the first sample (E_p before release when
    /// the bodies start at rest, as in the paper).
    pub e0: Option<f64>,
    losses: StepEnergy,
    escaped: f64,
}

impl EnergyLedger {
    /// Books the losses of one step.
    pub fn book(&mut self, contacts: &StepEnergy) {
        let l = &mut self.losses;
        l.damping_pp += contacts.damping_pp;
        l.damping_pc += contacts.damping_pc;
        l.friction_pp += contacts.friction_pp;
        l.friction_pc += contacts.friction_pc;
    }

    /// Books the kinetic energy `kinetic` (J) of a body frozen as it left the domain.
    pub fn escape(&mut self, kinetic: f64) {
        self.escaped += kinetic;
    }

    /// The sample of this instant from E_p, E_k and E_s (J) and the contacts of this step;
    /// the first sample sets E_0.
    pub fn sample(
        &mut self,
        step: u64,
        time: f64,
        potential: f64,
        kinetic: f64,
        elastic: f64,
        contacts: &StepEnergy,
    ) -> EnergySample {
        let l = &self.losses;
        let mut sample = EnergySample {
            step,
            time,
            potential,
            kinetic,
            elastic,
            damping_pp: l.damping_pp,
            damping_pc: l.damping_pc,
            friction_pp: l.friction_pp,
            friction_pc: l.friction_pc,
            escaped: self.escaped,
            closure_error: 0.0,
            contacts: contacts.contacts,
        };
        let e0 = *self.e0.get_or_insert(sample.total());
        sample.closure_error = (e0 - sample.total()) / e0;
        sample
    }
}
