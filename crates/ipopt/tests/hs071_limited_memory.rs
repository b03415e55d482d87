//! HS071 with Ipopt's limited-memory Hessian reaches the known optimum, whether asked for
//! in the options or implied by a problem without second derivatives.

mod common;

use gaitopt_ipopt::check::Hs071;
use gaitopt_ipopt::{solve, Hessian, Options};

#[test]
fn limited_memory_option_reaches_known_optimum() {
    let options = Options {
        hessian: Hessian::LimitedMemory,
        ..common::tight()
    };
    let result = solve(&mut Hs071, &options, None, None).unwrap();
    common::assert_hs071_optimum(&result, 1e-8);
}

#[test]
fn problem_without_hessian_falls_back_to_limited_memory() {
    // Exact is asked for, but NoHessian has no structure; its hessian_values would fail.
    let options = Options {
        hessian: Hessian::Exact,
        ..common::tight()
    };
    let mut problem = common::NoHessian { inner: Hs071 };
    let result = solve(&mut problem, &options, None, None).unwrap();
    common::assert_hs071_optimum(&result, 1e-8);
}
