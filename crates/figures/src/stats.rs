//! Least-squares straight lines (Fig. S4).

/// A fitted line `y = intercept + slope x` and its coefficient of determination.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearFit {
    /// Slope.
    pub slope: f64,
    /// Intercept at `x = 0`.
    pub intercept: f64,
    /// `R^2 = 1 - SS_res / SS_tot` (1 when every `y` is equal and fitted exactly).
    pub r2: f64,
}

impl LinearFit {
    /// The line's value at `x`.
    pub fn at(&self, x: f64) -> f64 {
        self.intercept + self.slope * x
    }
}

/// Ordinary least squares through `points`; `None` with fewer than two distinct `x`.
///
/// `slope = S_xy / S_xx`, `intercept = mean(y) - slope mean(x)`,
/// `R^2 = 1 - sum (y - fit)^2 / sum (y - mean(y))^2`.
pub fn linear_fit(points: &[(f64, f64)]) -> Option<LinearFit> {
    let n = points.len() as f64;
    if points.len() < 2 {
        return None;
    }
    let mx = points.iter().map(|p| p.0).sum::<f64>() / n;
    let my = points.iter().map(|p| p.1).sum::<f64>() / n;
    let sxx: f64 = points.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = points.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    if sxx.is_nan() || sxx <= 0.0 {
        return None;
    }
    let slope = sxy / sxx;
    let intercept = my - slope * mx;
    let ss_res: f64 = points
        .iter()
        .map(|p| (p.1 - intercept - slope * p.0).powi(2))
        .sum();
    let ss_tot: f64 = points.iter().map(|p| (p.1 - my).powi(2)).sum();
    let r2 = if ss_tot > 0.0 {
        1.0 - ss_res / ss_tot
    } else {
        1.0
    };
    Some(LinearFit {
        slope,
        intercept,
        r2,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// x = 1..4, y = 2, 4, 5, 8 by hand: mean x 2.5, mean y 4.75, S_xx = 5, S_xy = 9.5,
    /// slope 1.9, intercept 0, residuals 0.1, 0.2, -0.7, 0.4 (SS_res 0.70),
    /// SS_tot 18.75, R^2 = 1 - 0.7 / 18.75 = 0.962666...
    #[test]
    fn fit_matches_hand_computed_values() {
        let f = linear_fit(&[(1.0, 2.0), (2.0, 4.0), (3.0, 5.0), (4.0, 8.0)]).unwrap();
        assert!((f.slope - 1.9).abs() < 1e-12);
        assert!(f.intercept.abs() < 1e-12);
        assert!((f.r2 - (1.0 - 0.7 / 18.75)).abs() < 1e-12);
        assert!((f.at(2.0) - 3.8).abs() < 1e-12);
    }

    #[test]
    fn exact_line_has_r2_one_and_degenerate_input_none() {
        let f = linear_fit(&[(0.5, 1.0), (1.0, 2.0), (1.5, 3.0)]).unwrap();
        assert!((f.slope - 2.0).abs() < 1e-12 && (f.r2 - 1.0).abs() < 1e-12);
        assert!(linear_fit(&[(1.0, 2.0)]).is_none());
        assert!(linear_fit(&[(1.0, 2.0), (1.0, 3.0)]).is_none());
        let flat = linear_fit(&[(1.0, 2.0), (2.0, 2.0)]).unwrap();
        assert_eq!(flat.r2, 1.0);
    }
}
