//! Per-cycle random streams, counter-based (DESIGN.md Determinism): the
//! stream of cycle i is ChaCha12 keyed by the scenario seed with stream id i,
//! so a cycle's draws depend only on (seed, cycle index), never on thread
//! count or scheduling, and no generator is shared.

use rand_chacha::rand_core::SeedableRng;
use rand_chacha::ChaCha12Rng;

/// The random stream of one cycle.
pub fn cycle_stream(seed: u64, cycle: u64) -> ChaCha12Rng {
    let mut rng = ChaCha12Rng::seed_from_u64(seed);
    rng.set_stream(cycle);
    rng.set_word_pos(0);
    rng
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::Rng;

    #[test]
    fn streams_depend_on_seed_and_cycle_only() {
        let draw = |s, c| {
            let mut r = cycle_stream(s, c);
            (r.random::<u64>(), r.random::<u64>())
        };
        assert_eq!(draw(1, 7), draw(1, 7));
        assert_ne!(draw(1, 7), draw(1, 8));
        assert_ne!(draw(1, 7), draw(2, 7));
    }
}
