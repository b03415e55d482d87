//! Exact derivatives from `Dual` numbers agree with central finite differences for every
//! function of the crate, with respect to each of its inputs.

mod common;

use common::{central_difference, table_s3};
use gaitopt_ad::{Dual, Scalar};
use gaitopt_costs::human::{self, phi, psi};
use gaitopt_costs::muscle::{self, force_velocity_factor};
use gaitopt_costs::prosthesis::{self, ProsthesisCost};
use gaitopt_costs::{
    CostModel, MuscleParams, MuscleState, ProsthesisCostParams, Smoothing, Tendon,
};

const STEP: f64 = 1e-6;

/// Compares `d f / d x_i` from `f::<Dual<3>>` with central differences of `f::<f64>`.
fn check(name: &str, x: &[f64], f_dual: &dyn Fn(&[Dual<3>]) -> Dual<3>, f: &dyn Fn(&[f64]) -> f64) {
    let xd: Vec<Dual<3>> = x
        .iter()
        .enumerate()
        .map(|(i, &v)| Dual::variable(v, i))
        .collect();
    let y = f_dual(&xd);
    assert!(
        (y.re - f(x)).abs() <= 1e-14 * (1.0 + y.re.abs()),
        "{name}: value {} vs {}",
        y.re,
        f(x)
    );
    for i in 0..x.len() {
        let fd = central_difference(f, x, i, STEP * (1.0 + x[i].abs()));
        let ad = y.eps[i];
        assert!(
            (ad - fd).abs() <= 1e-6 * (1.0 + ad.abs()),
            "{name} at {x:?}: d/dx{i} dual {ad} vs finite difference {fd}"
        );
    }
}

fn human_rate<S: Scalar>(
    model: CostModel,
    p: &MuscleParams,
    tendon: Tendon,
    smoothing: &Smoothing,
    x: &[S],
) -> S {
    let state = MuscleState::new(p, tendon, x[0], x[1], x[2]);
    model.human_rate(p, &state, smoothing)
}

/// (force, force rate, v_mtu) points as fractions of F_iso and v_max: shortening,
/// lengthening, near-isometric, fast shortening, force falling.
fn muscle_points(p: &MuscleParams) -> Vec<[f64; 3]> {
    let (f, v) = (p.f_iso, p.v_max);
    vec![
        [0.3 * f, 2.0, 0.3 * v],
        [0.5 * f, -3.0, -0.4 * v],
        [0.2 * f, 0.0, 0.0],
        [0.02 * f, 0.5, 0.8 * v],
        [0.6 * f, -8.0, 0.05 * v],
        [0.1 * f, 1.0, -1.5 * v],
    ]
}

#[test]
fn human_cost_rates_by_force_force_rate_and_velocity() {
    for (name, p) in table_s3() {
        for model in CostModel::ALL {
            for tendon in [Tendon::Elastic, Tendon::Rigid] {
                for smoothing in [Smoothing::default(), Smoothing::EXACT] {
                    for x in muscle_points(&p) {
                        let vbar = MuscleState::new(&p, tendon, x[0], x[1], x[2]).vbar;
                        if smoothing == Smoothing::EXACT && vbar.abs() < 1e-3 {
                            continue; // the exact kink at vbar = 0 has no derivative
                        }
                        check(
                            &format!("{model} {name} {tendon:?}"),
                            &x,
                            &|x| human_rate(model, &p, tendon, &smoothing, x),
                            &|x| human_rate(model, &p, tendon, &smoothing, x),
                        );
                    }
                }
            }
        }
    }
}

/// With a rigid tendon the cost does not depend on the force rate; with an elastic one it
/// does, through the fibre velocity.
#[test]
fn force_rate_enters_only_through_an_elastic_tendon() {
    let (_, p) = table_s3()[6];
    let s = Smoothing::default();
    for model in [CostModel::AlexanderMinetti, CostModel::Work] {
        let x: [Dual<3>; 3] = [
            Dual::variable(0.3 * p.f_iso, 0),
            Dual::variable(2.0, 1),
            Dual::variable(0.02, 2),
        ];
        assert_eq!(human_rate(model, &p, Tendon::Rigid, &s, &x).eps[1], 0.0);
        let elastic = human_rate(model, &p, Tendon::Elastic, &s, &x).eps;
        // d/dFdot = d/dv_mtu / k_tendon.
        assert!((elastic[1] - elastic[2] / p.k_tendon).abs() < 1e-12 * elastic[2].abs());
    }
}

#[test]
fn muscle_building_blocks() {
    let (_, p) = table_s3()[0];
    let s = Smoothing::default();
    for a in [0.0, 0.1, 0.5, 1.0] {
        check("psi", &[a], &|x| psi(x[0]), &|x| psi(x[0]));
    }
    for v in [-1.5, -0.3, -0.01, 0.0, 1e-3, 0.01, 0.4, 0.95] {
        for sm in [s, Smoothing::EXACT] {
            if sm == Smoothing::EXACT && v == 0.0 {
                continue; // the exact kink has no derivative
            }
            check("phi", &[v], &|x| phi(x[0], &sm), &|x| phi(x[0], &sm));
        }
        check(
            "force_velocity_factor",
            &[v],
            &|x| force_velocity_factor(x[0], &s),
            &|x| force_velocity_factor(x[0], &s),
        );
        check(
            "activation",
            &[0.4 * p.f_iso, v],
            &|x| muscle::activation(&p, x[0], x[1], &s),
            &|x| muscle::activation(&p, x[0], x[1], &s),
        );
        check(
            "force_velocity_constraint",
            &[0.4 * p.f_iso, v],
            &|x| muscle::force_velocity_constraint(&p, x[0], x[1]),
            &|x| muscle::force_velocity_constraint(&p, x[0], x[1]),
        );
        check(
            "shortening_velocity_constraint",
            &[v],
            &|x| muscle::shortening_velocity_constraint(x[0], 0.95),
            &|x| muscle::shortening_velocity_constraint(x[0], 0.95),
        );
    }
    for tendon in [Tendon::Elastic, Tendon::Rigid] {
        check(
            "fibre_velocity",
            &[0.1, -4.0],
            &|x| muscle::fibre_velocity(&p, tendon, x[0], x[1]),
            &|x| muscle::fibre_velocity(&p, tendon, x[0], x[1]),
        );
    }
    check(
        "force_squared_rate",
        &[1.5],
        &|x| human::force_squared_rate(&p, x[0]),
        &|x| human::force_squared_rate(&p, x[0]),
    );
}

fn pros_rate<S: Scalar>(cost: ProsthesisCost, smoothing: &Smoothing, x: &[S]) -> S {
    let params = ProsthesisCostParams::from_metres(0.05, common::LENGTH);
    cost.rate(&params, x[0], x[1], x[2], smoothing)
}

#[test]
fn prosthesis_cost_rates_by_torque_torque_rate_and_angular_velocity() {
    let points = [
        [0.15, 0.8, 2.0],
        [-0.2, -1.5, 0.7],
        [0.01, 0.2, -3.0],
        [-0.05, 0.0, -0.5],
        [1e-4, 0.1, 0.3],
        [0.0, 0.0, 1.0],
    ];
    for cost in [
        ProsthesisCost::TorqueAndRateSquared,
        ProsthesisCost::TorqueSquared,
        ProsthesisCost::AbsoluteWork,
    ] {
        for x in points {
            check(
                &format!("{cost}"),
                &x,
                &|x| pros_rate(cost, &Smoothing::default(), x),
                &|x| pros_rate(cost, &Smoothing::default(), x),
            );
            if x[0] != 0.0 {
                check(
                    &format!("{cost} exact"),
                    &x,
                    &|x| pros_rate(cost, &Smoothing::EXACT, x),
                    &|x| pros_rate(cost, &Smoothing::EXACT, x),
                );
            }
        }
    }
    // The free functions agree with the enum.
    let p = ProsthesisCostParams::from_metres(0.05, common::LENGTH);
    let s = Smoothing::default();
    assert_eq!(
        prosthesis::torque_and_rate_squared(&p, 0.1, 0.3),
        CostModel::AlexanderMinetti.prosthesis_rate(&p, 0.1, 0.3, 7.0, &s)
    );
    assert_eq!(
        prosthesis::absolute_power(0.1, 2.0, &s),
        CostModel::Work.prosthesis_rate(&p, 0.1, 0.3, 2.0, &s)
    );
}
