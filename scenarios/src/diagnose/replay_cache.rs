//! Replays remembered within one diagnosis. A replay is deterministic (the
//! same experiment, settings and initial state give the same bits), and a
//! diagnosis asks for many of the same ones: every cause's fit starts at
//! the nominal model, the folds after the first start from the first
//! fold's solution on experiments it already replayed there, the held-out
//! cost re-runs the fit's solution, the pairs start from the single
//! causes' fits. The cache returns the stored outputs instead of
//! integrating again, so the diagnosis's result is bit-identical with and
//! without it (`a_remembered_replay_is_the_replay` below) and only cheaper.

use super::evaluate::Replayed;
use std::collections::HashMap;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

/// What a replay depends on besides the model and the measured inputs: the
/// experiment's index, every parameter override in the order applied, and
/// the initial values, as bit patterns (so -0.0 and 0.0, or two NaNs,
/// are told apart as the model would see them).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct ReplayKey {
    experiment: usize,
    settings: Vec<(String, u64)>,
    initial: Vec<(String, u64)>,
}

impl ReplayKey {
    /// The key of experiment `experiment` replayed with `settings` (all
    /// overrides, in order) from `initial`.
    pub fn new(experiment: usize, settings: &[(String, f64)], initial: &[(String, f64)]) -> Self {
        let bits = |v: &[(String, f64)]| v.iter().map(|(p, x)| (p.clone(), x.to_bits())).collect();
        Self {
            experiment,
            settings: bits(settings),
            initial: bits(initial),
        }
    }
}

/// Up to [`ReplayCache::CAPACITY`] replays (and failures, with their
/// message), shared by every evaluator of one diagnosis.
#[derive(Default)]
pub struct ReplayCache {
    map: Mutex<HashMap<ReplayKey, Arc<Result<Replayed, String>>>>,
    hits: AtomicUsize,
    misses: AtomicUsize,
}

impl ReplayCache {
    /// Most replays kept: each holds its output channels (4 channels × a few
    /// thousand samples × 8 bytes ≈ 0.1 MB for the boom's experiments), so
    /// at most a few hundred MB. When full it is emptied and refilled: the
    /// repeats are mostly near in time (a fit's folds, its held-out cost).
    pub const CAPACITY: usize = 2048;

    /// The replay of `key`, computed by `replay` when not remembered. Two
    /// threads asking for the same new key may both compute it (same
    /// result); the lock is not held while integrating.
    pub fn get_or_insert(
        &self,
        key: ReplayKey,
        replay: impl FnOnce() -> Result<Replayed, String>,
    ) -> Arc<Result<Replayed, String>> {
        if let Some(r) = self.map.lock().expect("replay cache").get(&key) {
            self.hits.fetch_add(1, Ordering::Relaxed);
            return r.clone();
        }
        self.misses.fetch_add(1, Ordering::Relaxed);
        let r = Arc::new(replay());
        let mut map = self.map.lock().expect("replay cache");
        if map.len() >= Self::CAPACITY {
            map.clear();
        }
        map.insert(key, r.clone());
        r
    }

    /// Replays served from memory and replays integrated, so far.
    pub fn counts(&self) -> (usize, usize) {
        (
            self.hits.load(Ordering::Relaxed),
            self.misses.load(Ordering::Relaxed),
        )
    }
}
