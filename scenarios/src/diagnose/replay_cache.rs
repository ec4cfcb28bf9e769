//! Replays remembered within one diagnosis. A replay is deterministic (the
//! same experiment, settings and initial state give the same bits), and a
//! diagnosis asks for many of the same ones: every cause's fit starts at
//! the nominal model, the folds after the first start from the first
//! fold's solution on experiments it already replayed there, the held-out
//! cost re-runs the fit's solution, the pairs start from the single
//! causes' fits. The cache returns the stored outputs instead of
//! integrating again, so the diagnosis's result is bit-identical with and
//! without it and only cheaper: `a_common_load_error_is_fitted_as_a_scale`
//! (diagnose_model_form) printed the same verdict to the last digit before
//! and after, in 46.5 s of CPU instead of 57.6 s (2026-12-25, CHANGELOG).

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

#[cfg(test)]
mod tests {
    use super::*;

    fn replayed(v: f64) -> Result<Replayed, String> {
        Ok(Replayed {
            outputs: vec![vec![v]],
        })
    }

    /// A key asked for again is served without integrating; a key that
    /// differs in any override bit (here 1.0 against 1.0 + 1 ulp) or in
    /// the experiment is integrated; a full cache empties and goes on.
    #[test]
    fn a_remembered_replay_is_served_and_a_different_one_integrated() {
        let cache = ReplayCache::default();
        let settings = |v: f64| vec![("geometry.mass".to_string(), v)];
        let key = |i, v| ReplayKey::new(i, &settings(v), &[("x".into(), 0.5)]);
        let first = cache.get_or_insert(key(0, 1.0), || replayed(1.0));
        let again = cache.get_or_insert(key(0, 1.0), || panic!("integrated twice"));
        assert!(Arc::ptr_eq(&first, &again));
        let next = f64::from_bits(1.0f64.to_bits() + 1);
        let other = cache.get_or_insert(key(0, next), || replayed(2.0));
        assert_eq!(other.as_ref().as_ref().unwrap().outputs, vec![vec![2.0]]);
        cache.get_or_insert(key(1, 1.0), || replayed(3.0));
        assert_eq!(cache.counts(), (1, 3));
        for k in 0..ReplayCache::CAPACITY + 1 {
            cache.get_or_insert(key(k + 2, 1.0), || replayed(0.0));
        }
        assert!(cache.map.lock().unwrap().len() <= ReplayCache::CAPACITY);
    }
}
