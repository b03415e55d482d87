//! Scales from the non-dimensional values of a solution to SI units.

use serde::Deserialize;

/// The base units of a solution: body mass `M`, leg length `l`, gravity `g`.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
pub struct Units {
    /// Body mass `M`, kg.
    pub mass_kg: f64,
    /// Leg length `l`, m.
    pub length_m: f64,
    /// Gravity `g`, m/s^2.
    pub gravity_m_s2: f64,
}

impl Default for Units {
    /// The paper's subject: 73.917 kg, 0.9538 m, 9.81 m/s^2.
    fn default() -> Self {
        Self {
            mass_kg: 73.917,
            length_m: 0.9538,
            gravity_m_s2: 9.81,
        }
    }
}

impl Units {
    /// Time unit `sqrt(l / g)`, s.
    pub fn time_s(&self) -> f64 {
        (self.length_m / self.gravity_m_s2).sqrt()
    }
    /// Force unit `M g`, N.
    pub fn force_n(&self) -> f64 {
        self.mass_kg * self.gravity_m_s2
    }
    /// Torque unit `M g l`, N m.
    pub fn torque_nm(&self) -> f64 {
        self.force_n() * self.length_m
    }
    /// Energy unit `M g l`, J.
    pub fn energy_j(&self) -> f64 {
        self.torque_nm()
    }
    /// Power unit `M g^1.5 l^0.5`, W.
    pub fn power_w(&self) -> f64 {
        self.mass_kg * self.power_w_per_kg()
    }
    /// Power per body mass `g^1.5 l^0.5`, W/kg (about 30.01 for the paper's subject).
    pub fn power_w_per_kg(&self) -> f64 {
        self.gravity_m_s2.powf(1.5) * self.length_m.sqrt()
    }
    /// Speed unit `sqrt(g l)`, m/s.
    pub fn speed_m_s(&self) -> f64 {
        (self.gravity_m_s2 * self.length_m).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_power_unit_is_about_30_w_per_kg() {
        let u = Units::default();
        assert!((u.power_w_per_kg() - 30.01).abs() < 0.01);
        assert!((u.time_s() - 0.3118).abs() < 1e-3);
    }
}
