//! Base units and the one place where SI values become non-dimensional and back.

/// A physical quantity, for conversion between SI and non-dimensional values.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    /// Plain number (radians, activations): scale 1.
    Dimensionless,
    /// kg, scale `M`.
    Mass,
    /// m, scale `l`.
    Length,
    /// s, scale `sqrt(l / g)`.
    Time,
    /// m/s, scale `sqrt(g l)`.
    Speed,
    /// m/s², scale `g`.
    Acceleration,
    /// rad/s, scale `sqrt(g / l)`.
    AngularVelocity,
    /// N, scale `M g`.
    Force,
    /// N m (torque), scale `M g l`.
    Torque,
    /// J, scale `M g l`.
    Energy,
    /// W, scale `M g^1.5 l^0.5`.
    Power,
    /// kg m², scale `M l²`.
    Inertia,
    /// N/m (tendon stiffness), scale `M g / l`.
    Stiffness,
    /// N m / rad (rotational stiffness), scale `M g l`.
    RotationalStiffness,
    /// N m s / rad (rotational damping), scale `M g l sqrt(l / g)`.
    RotationalDamping,
    /// N s (impulse), scale `M sqrt(g l)`.
    Impulse,
}

/// The base units `M` (mass), `l` (length) and `g` (gravity) and the derived scales.
///
/// A non-dimensional value `v` of quantity `Q` is `v_SI / scale(Q)`; every conversion in
/// this crate goes through [`Units::scale`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Units {
    /// Base mass `M`, kg (body mass without the prosthesis).
    pub mass: f64,
    /// Base length `l`, m (leg length).
    pub length: f64,
    /// Gravitational acceleration `g`, m/s².
    pub gravity: f64,
}

impl Units {
    /// The size of one non-dimensional unit of `q`, in SI.
    pub fn scale(&self, q: Quantity) -> f64 {
        let (m, l, g) = (self.mass, self.length, self.gravity);
        let t = (l / g).sqrt();
        match q {
            Quantity::Dimensionless => 1.0,
            Quantity::Mass => m,
            Quantity::Length => l,
            Quantity::Time => t,
            Quantity::Speed => (g * l).sqrt(),
            Quantity::Acceleration => g,
            Quantity::AngularVelocity => 1.0 / t,
            Quantity::Force => m * g,
            Quantity::Torque | Quantity::Energy | Quantity::RotationalStiffness => m * g * l,
            Quantity::Power => m * g.powf(1.5) * l.sqrt(),
            Quantity::Inertia => m * l * l,
            Quantity::Stiffness => m * g / l,
            Quantity::RotationalDamping => m * g * l * t,
            Quantity::Impulse => m * (g * l).sqrt(),
        }
    }

    /// SI value to non-dimensional.
    pub fn from_si(&self, q: Quantity, si: f64) -> f64 {
        si / self.scale(q)
    }

    /// Non-dimensional value to SI.
    pub fn to_si(&self, q: Quantity, value: f64) -> f64 {
        value * self.scale(q)
    }

    /// Time scale `sqrt(l / g)`, s.
    pub fn time(&self) -> f64 {
        self.scale(Quantity::Time)
    }
    /// Speed scale `sqrt(g l)`, m/s.
    pub fn speed(&self) -> f64 {
        self.scale(Quantity::Speed)
    }
    /// Force scale `M g`, N.
    pub fn force(&self) -> f64 {
        self.scale(Quantity::Force)
    }
    /// Torque scale `M g l`, N m.
    pub fn torque(&self) -> f64 {
        self.scale(Quantity::Torque)
    }
    /// Power scale `M g^1.5 l^0.5`, W.
    pub fn power(&self) -> f64 {
        self.scale(Quantity::Power)
    }
    /// Non-dimensional power to W/kg of base mass `M`.
    pub fn power_to_w_per_kg(&self, value: f64) -> f64 {
        self.to_si(Quantity::Power, value) / self.mass
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const PAPER: Units = Units {
        mass: 73.917,
        length: 0.9538,
        gravity: 9.81,
    };

    #[test]
    fn derived_scales_match_the_specification() {
        assert!((PAPER.time() - 0.31181).abs() < 1e-5);
        assert!((PAPER.speed() - 3.0589).abs() < 1e-4);
        assert!((PAPER.torque() - 691.6).abs() < 0.1);
        assert!((PAPER.power() - 2218.0).abs() < 1.0);
        assert!((PAPER.power_to_w_per_kg(1.0) - 30.01).abs() < 0.01);
    }

    #[test]
    fn round_trip() {
        for q in [
            Quantity::Inertia,
            Quantity::Stiffness,
            Quantity::RotationalDamping,
        ] {
            let v = PAPER.from_si(q, 3.5);
            assert!((PAPER.to_si(q, v) - 3.5).abs() < 1e-12);
        }
        assert!((PAPER.from_si(Quantity::Inertia, 3.177) - 0.04725).abs() < 5e-6);
    }
}
