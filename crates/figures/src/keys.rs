//! Names and orderings of swept keys' values (grouping, panels, legends).

use crate::sweep::parse_bool;

/// Distinct values in a natural order: numerically when all are numbers, `false` before
/// `true` for booleans, otherwise as text.
pub(crate) fn sorted_distinct(values: impl IntoIterator<Item = String>) -> Vec<String> {
    let mut v: Vec<String> = Vec::new();
    for x in values {
        if !v.contains(&x) {
            v.push(x);
        }
    }
    if v.iter().all(|x| x.parse::<f64>().is_ok()) {
        v.sort_by(|a, b| {
            let (a, b): (f64, f64) = (a.parse().unwrap_or(0.0), b.parse().unwrap_or(0.0));
            a.total_cmp(&b)
        });
    } else if v.iter().all(|x| parse_bool(x).is_some()) {
        v.sort_by_key(|x| parse_bool(x));
    } else {
        v.sort();
    }
    v
}

/// Whether two value texts denote the same value (numbers compared as numbers).
pub(crate) fn same_value(a: &str, b: &str) -> bool {
    match (a.parse::<f64>(), b.parse::<f64>()) {
        (Ok(x), Ok(y)) => (x - y).abs() <= 1e-9 * x.abs().max(1.0),
        _ => match (parse_bool(a), parse_bool(b)) {
            (Some(x), Some(y)) => x == y,
            _ => a == b,
        },
    }
}

/// How a value of `key` reads in a legend.
pub(crate) fn value_label(key: &str, value: &str) -> String {
    let num = value.parse::<f64>().ok().map(crate::solution::fmt_num);
    match key {
        "symmetry" => match parse_bool(value) {
            Some(true) => "symmetric".into(),
            Some(false) => "asymmetric".into(),
            None => format!("symmetry = {value}"),
        },
        "prosthesis.mass_factor" => format!("mass {} × foot", num.unwrap_or(value.into())),
        "speed" => format!("{} m/s", num.unwrap_or(value.into())),
        "lambda" => format!("λ = {}", num.unwrap_or(value.into())),
        "cost_model" => cost_model_label(value),
        "prosthesis.stiffness" => format!("K = {}", num.unwrap_or(value.into())),
        other => format!("{other} = {}", num.unwrap_or(value.into())),
    }
}

/// A cost model's name as the paper writes it.
pub(crate) fn cost_model_label(model: &str) -> String {
    match model {
        "alexander-minetti" => "Alexander-Minetti".into(),
        "force-squared" => "force-squared".into(),
        "work" => "work-based".into(),
        other => other.into(),
    }
}

/// Whether a human cost model's rate is an energy rate (so W/kg is meaningful).
pub(crate) fn human_cost_is_energy(model: &str) -> bool {
    matches!(model, "alexander-minetti" | "work")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_sort_numerically_and_bools_false_first() {
        let v = sorted_distinct(["1.3", "0.7", "1.3", "0.9"].map(String::from));
        assert_eq!(v, ["0.7", "0.9", "1.3"]);
        let v = sorted_distinct(["true", "false"].map(String::from));
        assert_eq!(v, ["false", "true"]);
    }

    #[test]
    fn labels_read_well() {
        assert_eq!(value_label("symmetry", "true"), "symmetric");
        assert_eq!(
            value_label("prosthesis.mass_factor", "0.50"),
            "mass 0.5 × foot"
        );
        assert_eq!(value_label("speed", "1.3"), "1.3 m/s");
        assert!(same_value("0.95", "0.950"));
        assert!(same_value("False", "false"));
    }
}
