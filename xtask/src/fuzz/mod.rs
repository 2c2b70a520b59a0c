//! `cargo xtask fuzz`: every loader (vehicle, component, cycle CSV and JSON, controller) fed
//! mutated copies of valid files. Whatever a loader accepts is used as the commands use it
//! (assembled, driven over a cycle), and nothing may panic, take more than a second, or
//! give a number that is not finite. A property test in proptest's runner, so a failure
//! shrinks to its fewest mutations; cargo fuzz would need a nightly toolchain.

mod mutate;

// The loaders and what each promises are the library's; the mutation and the runner are here.
use hybrid_ems::fuzz as targets;

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestCaseError, TestRng, TestRunner};
use std::time::{Duration, Instant};

pub use hybrid_ems::fuzz::Target;

/// Longest a single case may take.
const CASE_LIMIT: Duration = Duration::from_secs(1);

/// Runs `cases` cases spread over the targets (all, or `only`), from `seed`; an error
/// names the target, the seed file, the mutations and what went wrong.
pub fn fuzz(cases: u32, seed: u64, only: Option<&str>) -> Result<(), String> {
    let targets = targets::all()?;
    let chosen: Vec<&Target> = targets
        .iter()
        .filter(|t| only.is_none_or(|o| o == t.name))
        .collect();
    if chosen.is_empty() {
        let names: Vec<&str> = targets.iter().map(|t| t.name).collect();
        return Err(format!("--target: one of {}", names.join(", ")));
    }
    let per = (cases / chosen.len() as u32).max(1);
    let started = Instant::now();
    for t in chosen {
        let t0 = Instant::now();
        let stats = run_target(t, per, seed)?;
        eprintln!(
            "fuzz: {:<11} {per} cases in {:.1} s: {} accepted and used, {} refused with a message",
            t.name,
            t0.elapsed().as_secs_f64(),
            stats.0,
            stats.1
        );
    }
    say!(
        "fuzz: no panic, no case over {} s, no non-finite result in {} s",
        CASE_LIMIT.as_secs(),
        started.elapsed().as_secs_f64().round()
    );
    Ok(())
}

fn run_target(t: &Target, cases: u32, seed: u64) -> Result<(u32, u32), String> {
    let config = Config {
        cases,
        failure_persistence: None,
        max_shrink_iters: 2000,
        ..Config::default()
    };
    let mut key = [0u8; 32];
    key[..8].copy_from_slice(&seed.to_le_bytes());
    key[8..16].copy_from_slice(&(t.name.len() as u64).to_le_bytes());
    let rng = TestRng::from_seed(RngAlgorithm::ChaCha, &key);
    let mut runner = TestRunner::new_with_rng(config, rng);
    let accepted = std::sync::atomic::AtomicU32::new(0);
    let refused = std::sync::atomic::AtomicU32::new(0);
    let strategy = (
        0..t.seeds.len(),
        prop::collection::vec(mutate::mutation(), 1..3),
    );
    let result = runner.run(&strategy, |(i, muts)| {
        let mut bytes = t.seeds[i].1.clone().into_bytes();
        for m in &muts {
            mutate::apply(&mut bytes, m);
        }
        let t0 = Instant::now();
        let outcome = (t.check)(&bytes);
        let took = t0.elapsed();
        if took > CASE_LIMIT {
            return Err(TestCaseError::fail(format!("took {took:?}")));
        }
        match outcome {
            Ok(true) => accepted.fetch_add(1, std::sync::atomic::Ordering::Relaxed),
            Ok(false) => refused.fetch_add(1, std::sync::atomic::Ordering::Relaxed),
            Err(e) => return Err(TestCaseError::fail(e)),
        };
        Ok(())
    });
    result.map_err(|e| format!("fuzz {}: {e}", t.name))?;
    Ok((accepted.into_inner(), refused.into_inner()))
}
