//! Solves from several threads are safe (serialised by the crate's lock) and give
//! bit-identical results to the same solves run one after another.

mod common;

use gaitopt_ipopt::check::Hs071;
use gaitopt_ipopt::{solve, Options, SolveResult};

const THREADS: usize = 4;
const SOLVES_PER_THREAD: usize = 25;

/// One solve with options that vary by index, so the threads do not all solve the same.
fn solve_number(k: usize) -> SolveResult {
    let options = Options {
        tol: [1e-6, 1e-8, 1e-10][k % 3],
        ..Options::default()
    };
    solve(&mut Hs071, &options, None, None).unwrap()
}

fn fingerprint(result: &SolveResult) -> Vec<u64> {
    let mut bits = vec![result.objective.to_bits(), result.iterations as u64];
    bits.extend(result.x.iter().chain(&result.g).map(|v| v.to_bits()));
    bits.extend(result.multipliers.g.iter().map(|v| v.to_bits()));
    bits
}

#[test]
fn four_threads_match_a_serial_run_bit_for_bit() {
    let serial: Vec<Vec<u64>> = (0..THREADS * SOLVES_PER_THREAD)
        .map(|k| fingerprint(&solve_number(k)))
        .collect();

    let parallel: Vec<Vec<Vec<u64>>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..THREADS)
            .map(|t| {
                scope.spawn(move || {
                    (0..SOLVES_PER_THREAD)
                        .map(|i| fingerprint(&solve_number(t * SOLVES_PER_THREAD + i)))
                        .collect()
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });

    for (t, results) in parallel.iter().enumerate() {
        for (i, bits) in results.iter().enumerate() {
            assert_eq!(
                bits,
                &serial[t * SOLVES_PER_THREAD + i],
                "thread {t}, solve {i}"
            );
        }
    }
}
