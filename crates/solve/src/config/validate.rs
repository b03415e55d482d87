//! Range checks of a config: every rule that does not need the model, each naming the
//! field, the value and what is allowed.

use super::{invalid, Config, ConfigError, ProsthesisConfig, StrategyConfig};

/// `Err` naming `field`, its `value` and what is `allowed`, unless the value is `ok`
/// (written so that NaN, for which every comparison is false, is refused).
fn require(ok: bool, field: &str, value: impl ToString, allowed: &str) -> Result<(), ConfigError> {
    if ok {
        Ok(())
    } else {
        Err(invalid(field, value, allowed))
    }
}

impl StrategyConfig {
    /// Checks the settings that depend on the problem's sub-steps (`"auto"` ones are
    /// known only with the model).
    pub(super) fn validate_substeps(&self, substeps: usize) -> Result<(), ConfigError> {
        require(
            self.hessian_substeps <= substeps,
            "strategy.hessian_substeps",
            self.hessian_substeps,
            &format!("0 (the problem's own) ..= substeps = {substeps}"),
        )
    }

    /// Checks the search and staging settings (`substeps`: the problem's own, when given
    /// as a count).
    fn validate(&self, substeps: Option<usize>) -> Result<(), ConfigError> {
        require(
            (1..=1024).contains(&self.starts),
            "strategy.starts",
            self.starts,
            "1 ..= 1024 (at most `seeds`: no screening)",
        )?;
        if let Some(n) = substeps {
            self.validate_substeps(n)?;
        }
        require(
            self.middle_substeps != 1 && self.middle_substeps <= 100,
            "strategy.middle_substeps",
            self.middle_substeps,
            "0 (no intermediate stage) or 2 ..= 100 (the stage is skipped unless it is below `substeps`)",
        )?;
        if let Some(f) = self.stage_smoothing {
            require(
                (1.0..=1000.0).contains(&f),
                "strategy.stage_smoothing",
                f,
                "1 (no widening) ..= 1000, or leave it out (10 for the work-based cost, else 1)",
            )?;
        }
        require(
            self.refine_substeps <= 100,
            "strategy.refine_substeps",
            self.refine_substeps,
            "0 (no refinement) ..= 100 (a refinement needs more than `substeps`)",
        )?;
        require(
            self.screen_max_iter >= 1,
            "strategy.screen_max_iter",
            self.screen_max_iter,
            ">= 1",
        )?;
        require(
            self.warm_mu_init > 0.0 && self.warm_mu_init <= 1.0,
            "strategy.warm_mu_init",
            self.warm_mu_init,
            "0 < warm_mu_init <= 1",
        )?;
        if let Some(k) = self.init_seeds {
            require(
                (1..=64).contains(&k),
                "strategy.init_seeds",
                k,
                "1 ..= 64 (or leave it out: `seeds`)",
            )?;
        }
        require(
            self.runaway_regularization > 0.0,
            "strategy.runaway_regularization",
            self.runaway_regularization,
            "> 0 (or strategy.runaway_iterations = 0: no guard)",
        )?;
        require(
            self.screen_violation > 0.0,
            "strategy.screen_violation",
            self.screen_violation,
            "> 0",
        )?;
        require(
            self.reach_tolerance > 0.0,
            "strategy.reach_tolerance",
            self.reach_tolerance,
            "> 0",
        )?;
        if let Some(j) = self.stop_above {
            require(
                j.is_finite(),
                "strategy.stop_above",
                j,
                "a finite objective (or leave it out: no stop)",
            )?;
        }
        require(
            (0.0..=1.0).contains(&self.stop_margin),
            "strategy.stop_margin",
            self.stop_margin,
            "0 ..= 1",
        )?;
        let ot = &self.optimum_tolerance;
        for (name, v) in [
            ("strategy.optimum_tolerance.stride_time", ot.stride_time),
            ("strategy.optimum_tolerance.duty", ot.duty),
            ("strategy.optimum_tolerance.peak_torque", ot.peak_torque),
        ] {
            require((0.0..1.0).contains(&v), name, v, "0 <= tolerance < 1")?;
        }
        Ok(())
    }
}

impl ProsthesisConfig {
    /// Checks the prosthesis's mass, passive law and cost constants.
    fn validate(&self) -> Result<(), ConfigError> {
        require(
            self.mass_factor > 0.0 && self.mass_factor <= 10.0,
            "prosthesis.mass_factor",
            self.mass_factor,
            "0 < mass_factor <= 10",
        )?;
        require(
            self.stiffness > 0.0,
            "prosthesis.stiffness",
            self.stiffness,
            "a positive stiffness",
        )?;
        require(
            self.damping_factor >= 0.0,
            "prosthesis.damping_factor",
            self.damping_factor,
            ">= 0",
        )?;
        require(
            self.cost_moment_arm > 0.0 && self.cost_moment_arm < 2.0,
            "prosthesis.cost_moment_arm",
            self.cost_moment_arm,
            "a length in (0, 2) m",
        )?;
        require(self.eps >= 0.0, "prosthesis.eps", self.eps, ">= 0")?;
        self.impedance.validate()?;
        self.limits.validate(self.kind)
    }
}

impl super::ImpedanceConfig {
    /// Each range finite and ordered; the stiffness non-negative, the equilibrium within
    /// a half turn.
    fn validate(&self) -> Result<(), ConfigError> {
        let ([k_min, _], [e_min, e_max]) = (self.stiffness, self.equilibrium);
        for (name, [lo, hi], in_range, allowed) in [
            (
                "prosthesis.impedance.stiffness",
                self.stiffness,
                k_min >= 0.0,
                "[min, max] N m/rad with 0 <= min <= max (finite)",
            ),
            (
                "prosthesis.impedance.damping",
                self.damping,
                true,
                "[min, max] N m s/rad with min <= max (finite)",
            ),
            (
                "prosthesis.impedance.equilibrium",
                self.equilibrium,
                e_min >= -180.0 && e_max <= 180.0,
                "[min, max] degrees with -180 <= min <= max <= 180",
            ),
        ] {
            let ordered = lo.is_finite() && hi.is_finite() && lo <= hi;
            require(ordered && in_range, name, format!("[{lo}, {hi}]"), allowed)?;
        }
        Ok(())
    }
}

impl super::DriveLimitsConfig {
    /// Checks each limit's range and that the motor comes with its transmission ratio.
    // `!(x > a)` also rejects NaN
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    fn validate(&self, kind: super::ProsthesisKind) -> Result<(), ConfigError> {
        let any = self.speed.is_some() || self.power.is_some() || self.motor.is_some();
        if any && kind == super::ProsthesisKind::Passive {
            return Err(invalid(
                "prosthesis.limits",
                "set",
                "drive limits only with a motor, prosthesis.kind = \"robotic\" or \"impedance\" \
                 (a passive foot has no motor)",
            ));
        }
        if let Some(w) = self.speed {
            require(
                w > 0.0 && w <= 200.0,
                "prosthesis.limits.speed",
                w,
                "an ankle speed in (0, 200] rad/s",
            )?;
        }
        if let Some(p) = self.power {
            require(
                p > 0.0 && p <= 10_000.0,
                "prosthesis.limits.power",
                p,
                "a power in (0, 10000] W",
            )?;
        }
        match (&self.motor, self.ratio) {
            (Some(m), _) if !m.is_file() => Err(invalid(
                "prosthesis.limits.motor",
                m.display(),
                "an existing motor file (e.g. configs/motors/maxon-ec-4pole-32-hd-48v.toml)",
            )),
            (Some(_), None) => Err(invalid(
                "prosthesis.limits.ratio",
                "(absent)",
                "a transmission ratio with prosthesis.limits.motor (motor turns per ankle turn; gaitopt design finds the best)",
            )),
            (None, Some(n)) => Err(invalid(
                "prosthesis.limits.ratio",
                n,
                "only together with prosthesis.limits.motor",
            )),
            (Some(_), Some(n)) if !(n > 0.0 && n <= 1000.0) => Err(invalid(
                "prosthesis.limits.ratio",
                n,
                "a ratio in (0, 1000]",
            )),
            _ => match self.efficiency {
                Some(e) if self.motor.is_none() => Err(invalid(
                    "prosthesis.limits.efficiency",
                    e,
                    "only together with prosthesis.limits.motor",
                )),
                Some(e) if !(e > 0.0 && e <= 1.0) => Err(invalid(
                    "prosthesis.limits.efficiency",
                    e,
                    "0 < efficiency <= 1",
                )),
                _ => Ok(()),
            },
        }
    }
}

impl Config {
    /// Checks every range that does not need the model.
    pub fn validate(&self) -> Result<(), ConfigError> {
        if let Err(allowed) =
            gaitopt_transcription::lambda_allowed(self.lambda, self.prosthesis.kind)
        {
            return Err(invalid("lambda", self.lambda, allowed));
        }
        require(
            self.speed > 0.0 && self.speed <= 3.0,
            "speed",
            self.speed,
            "a walking speed in (0, 3] m/s",
        )?;
        require(
            (1..=64).contains(&self.seeds),
            "seeds",
            self.seeds,
            "1 ..= 64",
        )?;
        self.strategy.validate(self.substeps.count())?;
        self.validate_transcription()?;
        self.prosthesis.validate()?;
        self.smoothing
            .validate()
            .map_err(|e| invalid("smoothing", format!("{:?}", self.smoothing), &e.to_string()))?;
        self.solver
            .validate()
            .map_err(|e| invalid(&format!("solver.{}", e.name), &e.value, &e.reason))?;
        Ok(())
    }

    /// Checks the grid, the dynamics' settings, the clearance and the phase durations.
    fn validate_transcription(&self) -> Result<(), ConfigError> {
        require(
            (1..=50).contains(&self.segments),
            "segments",
            self.segments,
            "1 ..= 50 per phase",
        )?;
        if let Some(n) = self.substeps.count() {
            require(
                (1..=100).contains(&n),
                "substeps",
                n,
                "1 ..= 100 per segment, or \"auto\" (the fewest stable ones, at least 4)",
            )?;
        }
        require(
            self.stabilization >= 0.0 && self.stabilization <= 1e3,
            "stabilization",
            self.stabilization,
            "0 ..= 1000",
        )?;
        require(
            self.vbar_max > 0.0 && self.vbar_max < 1.0,
            "vbar_max",
            self.vbar_max,
            "0 < vbar_max < 1",
        )?;
        require(
            self.friction >= 0.0,
            "friction",
            self.friction,
            ">= 0 (0 = unlimited)",
        )?;
        require(
            self.clearance >= 0.0 && self.clearance < 0.2,
            "clearance",
            self.clearance,
            "0 <= clearance < 0.2 m",
        )?;
        require(
            self.clearance_margin >= 0.0 && self.clearance_margin <= 0.01,
            "clearance_margin",
            self.clearance_margin,
            "0 <= clearance_margin <= 0.01 m",
        )?;
        require(
            self.clearance_per_substep <= 16,
            "clearance_per_substep",
            self.clearance_per_substep,
            "0 ..= 16 samples per sub-step (0 = at the nodes only)",
        )?;
        require(
            self.duration_min > 0.0 && self.duration_max > self.duration_min,
            "duration_min",
            self.duration_min,
            "0 < duration_min < duration_max",
        )
    }
}
