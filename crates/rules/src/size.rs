//! How much memory and time a forward run will take, known before it starts: a streamed run
//! ([`simulate_streamed`](crate::simulate_streamed), what `simulate` does), whose memory
//! grows only by the SOC series and the result built from it (and by the per-step CSV when
//! one is written), and the PMP's shooting on a [`Prepared`](crate::Prepared) cycle, which
//! stores every step's model and keeps two runs. Each estimate bounds the peak from above
//! (measured against the real peak by `crates/rules/tests/sizing.rs`).

/// The size of a forward run, known before it starts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSize {
    /// Steps driven (the cycle's times its repeats).
    pub steps: usize,
    /// Peak memory, estimated from above (bytes).
    pub bytes: f64,
    /// Rough time (s) on a 2-core machine.
    pub seconds: f64,
}

/// What the program holds besides the run: its code, the vehicle, the charging optimum.
const BASE_BYTES: f64 = 40e6;
/// A step's model with the caches a run fills and its view, stored: 1.7 kB measured for
/// the Civic IMA (PMP on a 10⁵-step trace, 2.4 kB a step in all), bounded here by 3 kB.
const STORED_STEP_BYTES: f64 = 3e3;
/// What a run keeps of each step: the SOC series (8 B), the laid-out cycle (speed, grade
/// and gear, 17 B, up to twice that as it grows) and the result's SOC series as a JSON value
/// (32 B) and text (about 25 B, twice as its buffer grows).
const KEPT_BYTES_PER_STEP: f64 = 8.0 + 34.0 + 32.0 + 50.0;
/// A step's operating point, note, speed and SOC in a run that keeps its steps.
const RUN_STEP_BYTES: f64 = 300.0;
/// Characters a cell of the per-step CSV takes, with its comma (10 on average measured, up
/// to 21 for `-0.12345678901234567`), and twice that while the text's buffer grows.
const CSV_BYTES_PER_CELL: f64 = 2.0 * 16.0;
/// Steps a streamed run makes at once (the `drive` module's chunk).
const CHUNK_STEPS: f64 = 4096.0;
/// Time per step of a streamed run, and per step of the PMP's trace (40 shootings of
/// candidates), on this 2-core machine while shared: about 6 µs and 1 ms.
const STREAMED_S_PER_STEP: f64 = 6e-6;
const PMP_S_PER_STEP: f64 = 1e-3;

/// A streamed run of `steps` steps; `csv_columns` the per-step CSV's columns when one is
/// written.
pub fn streamed_size(steps: usize, csv_columns: Option<usize>) -> RunSize {
    let n = steps as f64;
    let csv = csv_columns.map_or(0.0, |c| n * c as f64 * CSV_BYTES_PER_CELL);
    RunSize {
        steps,
        bytes: BASE_BYTES + CHUNK_STEPS * STORED_STEP_BYTES + n * KEPT_BYTES_PER_STEP + csv,
        seconds: n * STREAMED_S_PER_STEP,
    }
}

/// The PMP's shooting on a trace of `steps` steps: every step stored, two runs kept (the
/// best so far and the current one); `csv_columns` as for [`streamed_size`].
pub fn pmp_size(steps: usize, csv_columns: Option<usize>) -> RunSize {
    let n = steps as f64;
    let csv = csv_columns.map_or(0.0, |c| n * c as f64 * CSV_BYTES_PER_CELL);
    RunSize {
        steps,
        bytes: BASE_BYTES
            + n * (STORED_STEP_BYTES + 2.0 * RUN_STEP_BYTES + KEPT_BYTES_PER_STEP)
            + csv,
        seconds: n * PMP_S_PER_STEP,
    }
}
