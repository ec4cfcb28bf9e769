//! A model's own random stream for one cycle (a sea state's phases): ChaCha12,
//! counter-based like the batch's parameter draws (`scenarios::rng`), keyed
//! by the scenario seed mixed with a constant of its own, so its numbers are
//! independent of the parameter draws of the same (seed, cycle), and depend
//! on (seed, cycle) only, never on `--jobs` or `--shard`.

use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha12Rng;

/// Key of the models' streams, mixed into the seed ("SEASTATE" in ASCII).
const MODEL_STREAM_KEY: u64 = 0x5345_4153_5441_5445;

/// A model's random stream of cycle `cycle` of a run with seed `seed`.
pub struct ModelStream(ChaCha12Rng);

impl ModelStream {
    /// The stream of (seed, cycle).
    pub fn new(seed: u64, cycle: u64) -> Self {
        let mut rng = ChaCha12Rng::seed_from_u64(seed ^ MODEL_STREAM_KEY);
        rng.set_stream(cycle);
        rng.set_word_pos(0);
        Self(rng)
    }

    /// The next uniform number in [0, 1) (53 random bits).
    pub fn uniform(&mut self) -> f64 {
        (self.0.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_depend_on_seed_and_cycle_only() {
        let draw = |s, c| {
            let mut r = ModelStream::new(s, c);
            (r.uniform(), r.uniform())
        };
        assert_eq!(draw(1, 7), draw(1, 7));
        assert_ne!(draw(1, 7), draw(1, 8));
        assert_ne!(draw(1, 7), draw(2, 7));
        let u = draw(3, 4);
        assert!((0.0..1.0).contains(&u.0) && (0.0..1.0).contains(&u.1));
    }
}
