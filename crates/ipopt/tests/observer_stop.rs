//! The observer sees every iteration and can stop the solve.

mod common;

use std::ops::ControlFlow;

use gaitopt_ipopt::check::Hs071;
use gaitopt_ipopt::{solve, IterationInfo, Observer, Options, Status};

/// Records every iteration and asks to stop after `stop_after`.
struct Recorder {
    seen: Vec<IterationInfo>,
    stop_after: Option<usize>,
}

impl Observer for Recorder {
    fn on_iteration(&mut self, info: &IterationInfo) -> ControlFlow<()> {
        self.seen.push(*info);
        match self.stop_after {
            Some(last) if info.iteration >= last => ControlFlow::Break(()),
            _ => ControlFlow::Continue(()),
        }
    }
}

#[test]
fn break_from_observer_is_user_requested_stop() {
    let mut recorder = Recorder {
        seen: Vec::new(),
        stop_after: Some(3),
    };
    let result = solve(&mut Hs071, &Options::default(), Some(&mut recorder), None).unwrap();
    assert_eq!(result.status, Status::UserRequestedStop);
    assert_eq!(result.iterations, 3);
    assert_eq!(recorder.seen.len(), 4, "iterations 0 to 3");
    assert!(!result.status.is_success());
}

#[test]
fn observer_sees_iterations_in_order() {
    let mut recorder = Recorder {
        seen: Vec::new(),
        stop_after: None,
    };
    let result = solve(&mut Hs071, &Options::default(), Some(&mut recorder), None).unwrap();
    assert_eq!(result.status, Status::SolveSucceeded);
    let numbers: Vec<usize> = recorder.seen.iter().map(|info| info.iteration).collect();
    assert_eq!(numbers, (0..=result.iterations).collect::<Vec<_>>());
    let first = recorder.seen[0];
    // The start (1, 5, 5, 1), pushed inside the bounds, violates x·x = 40 by about 12.
    assert!(
        first.inf_pr > 10.0 && first.mu > 0.0 && !first.restoration,
        "{first:?}"
    );
    let last = recorder.seen.last().unwrap();
    assert!(last.inf_pr < 1e-6 && last.inf_du < 1e-6, "{last:?}");
}
