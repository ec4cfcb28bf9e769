//! Sobol' low-discrepancy points (Sobol' 1967) with the direction numbers
//! of Joe & Kuo (2008, "Constructing Sobol sequences with better
//! two-dimensional projections", SIAM J. Sci. Comput. 30, 2635–2654; file
//! new-joe-kuo-6.21201, the table SALib and SciPy ship), in Gray-code order
//! (Antonov & Saleev 1979), optionally scrambled by a random linear matrix
//! and a digital shift (Matoušek 1998, "On the L2-discrepancy for anchored
//! boxes", J. Complexity 14; the scrambling SciPy's `qmc.Sobol` applies).
//! Scrambling keeps the net structure (every dimension of the first 2^m
//! points stratified in 2^m equal cells) and makes the estimates unbiased
//! and their spread over seeds measurable.

use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Bits per coordinate: at most 2^32 points.
const BITS: usize = 32;

/// Joe–Kuo primitive polynomials and initial direction numbers for
/// dimensions 2..=64: (a, [m_1 .. m_s]) with degree s = the list's length
/// (dimension 1 is the van der Corput sequence).
const JOE_KUO: [(u32, &[u32]); 63] = [
    (0, &[1]),
    (1, &[1, 3]),
    (1, &[1, 3, 1]),
    (2, &[1, 1, 1]),
    (1, &[1, 1, 3, 3]),
    (4, &[1, 3, 5, 13]),
    (2, &[1, 1, 5, 5, 17]),
    (4, &[1, 1, 5, 5, 5]),
    (7, &[1, 1, 7, 11, 19]),
    (11, &[1, 1, 5, 1, 1]),
    (13, &[1, 1, 1, 3, 11]),
    (14, &[1, 3, 5, 5, 31]),
    (1, &[1, 3, 3, 9, 7, 49]),
    (13, &[1, 1, 1, 15, 21, 21]),
    (16, &[1, 3, 1, 13, 27, 49]),
    (19, &[1, 1, 1, 15, 7, 5]),
    (22, &[1, 3, 1, 15, 13, 25]),
    (25, &[1, 1, 5, 5, 19, 61]),
    (1, &[1, 3, 7, 11, 23, 15, 103]),
    (4, &[1, 3, 7, 13, 13, 15, 69]),
    (7, &[1, 1, 3, 13, 7, 35, 63]),
    (8, &[1, 3, 5, 9, 1, 25, 53]),
    (14, &[1, 3, 1, 13, 9, 35, 107]),
    (19, &[1, 3, 1, 5, 27, 61, 31]),
    (21, &[1, 1, 5, 11, 19, 41, 61]),
    (28, &[1, 3, 5, 3, 3, 13, 69]),
    (31, &[1, 1, 7, 13, 1, 19, 1]),
    (32, &[1, 3, 7, 5, 13, 19, 59]),
    (37, &[1, 1, 3, 9, 25, 29, 41]),
    (41, &[1, 3, 5, 13, 23, 1, 55]),
    (42, &[1, 3, 7, 3, 13, 59, 17]),
    (50, &[1, 3, 1, 3, 5, 53, 69]),
    (55, &[1, 1, 5, 5, 23, 33, 13]),
    (56, &[1, 1, 7, 7, 1, 61, 123]),
    (59, &[1, 1, 7, 9, 13, 61, 49]),
    (62, &[1, 3, 3, 5, 3, 55, 33]),
    (14, &[1, 3, 1, 15, 31, 13, 49, 245]),
    (21, &[1, 3, 5, 15, 31, 59, 63, 97]),
    (22, &[1, 3, 1, 11, 11, 11, 77, 249]),
    (38, &[1, 3, 1, 11, 27, 43, 71, 9]),
    (47, &[1, 1, 7, 15, 21, 11, 81, 45]),
    (49, &[1, 3, 7, 3, 25, 31, 65, 79]),
    (50, &[1, 3, 1, 1, 19, 11, 3, 205]),
    (52, &[1, 1, 5, 9, 19, 21, 29, 157]),
    (56, &[1, 3, 7, 11, 1, 33, 89, 185]),
    (67, &[1, 3, 3, 3, 15, 9, 79, 71]),
    (70, &[1, 3, 7, 11, 15, 39, 119, 27]),
    (84, &[1, 1, 3, 1, 11, 31, 97, 225]),
    (97, &[1, 1, 1, 3, 23, 43, 57, 177]),
    (103, &[1, 3, 7, 7, 17, 17, 37, 71]),
    (115, &[1, 3, 1, 5, 27, 63, 123, 213]),
    (122, &[1, 1, 3, 5, 11, 43, 53, 133]),
    (8, &[1, 3, 5, 5, 29, 17, 47, 173, 479]),
    (13, &[1, 3, 3, 11, 3, 1, 109, 9, 69]),
    (16, &[1, 1, 1, 5, 17, 39, 23, 5, 343]),
    (22, &[1, 3, 1, 5, 25, 15, 31, 103, 499]),
    (25, &[1, 1, 1, 11, 11, 17, 63, 105, 183]),
    (44, &[1, 1, 5, 11, 9, 29, 97, 231, 363]),
    (47, &[1, 1, 5, 15, 19, 45, 41, 7, 383]),
    (52, &[1, 3, 7, 7, 31, 19, 83, 137, 221]),
    (55, &[1, 1, 1, 3, 23, 15, 111, 223, 83]),
    (59, &[1, 1, 5, 13, 31, 15, 55, 25, 161]),
    (62, &[1, 1, 3, 13, 25, 47, 39, 87, 257]),
];

/// Most dimensions supported.
pub const MAX_DIMENSIONS: usize = JOE_KUO.len() + 1;

/// A Sobol' sequence in `dim` dimensions.
#[derive(Clone, Debug)]
pub struct SobolSequence {
    /// Direction numbers per dimension, `BITS` each (first = most significant).
    directions: Vec<[u32; BITS]>,
    /// The current point's integer coordinates.
    state: Vec<u32>,
    /// Index of the next point.
    index: u64,
}

/// The direction numbers of dimension `d` (0-based).
fn directions(d: usize) -> [u32; BITS] {
    let mut v = [0u32; BITS];
    if d == 0 {
        for (k, x) in v.iter_mut().enumerate() {
            *x = 1 << (BITS - 1 - k);
        }
        return v;
    }
    let (a, m) = JOE_KUO[d - 1];
    let s = m.len();
    for k in 0..BITS {
        v[k] = if k < s {
            m[k] << (BITS - 1 - k)
        } else {
            // v_k = a_1 v_{k-1} ^ ... ^ a_{s-1} v_{k-s+1} ^ v_{k-s} ^ (v_{k-s} >> s)
            let mut x = v[k - s] ^ (v[k - s] >> s);
            for l in 1..s {
                if (a >> (s - 1 - l)) & 1 == 1 {
                    x ^= v[k - l];
                }
            }
            x
        };
    }
    v
}

/// L v over GF(2) for a lower-triangular L with unit diagonal whose row r
/// (digit r, most significant first) is `rows[r]`.
fn times_lower(rows: &[u32; BITS], v: u32) -> u32 {
    (0..BITS).fold(0, |out, r| {
        if (rows[r] & v).count_ones() % 2 == 1 {
            out | 1 << (BITS - 1 - r)
        } else {
            out
        }
    })
}

impl SobolSequence {
    /// The unscrambled sequence; its first point is the origin. Panics
    /// beyond [`MAX_DIMENSIONS`] (callers check).
    pub fn new(dim: usize) -> SobolSequence {
        assert!(
            dim <= MAX_DIMENSIONS,
            "Sobol' sequence of {dim} > {MAX_DIMENSIONS} dimensions"
        );
        SobolSequence {
            directions: (0..dim).map(directions).collect(),
            state: vec![0; dim],
            index: 0,
        }
    }

    /// The sequence scrambled by linear matrices and a digital shift drawn
    /// from `seed`.
    pub fn scrambled(dim: usize, seed: u64) -> SobolSequence {
        let mut s = SobolSequence::new(dim);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        for d in 0..dim {
            let mut rows = [0u32; BITS];
            for (r, row) in rows.iter_mut().enumerate() {
                let below = if r == 0 { 0 } else { u32::MAX << (BITS - r) };
                *row = (rng.next_u32() & below) | 1 << (BITS - 1 - r);
            }
            for v in s.directions[d].iter_mut() {
                *v = times_lower(&rows, *v);
            }
            s.state[d] = rng.next_u32();
        }
        s
    }

    /// The next point, each coordinate in (0, 1) (the centre of its
    /// 2^-32 cell, so an inverse CDF never sees 0 or 1).
    pub fn next_point(&mut self) -> Vec<f64> {
        let p = self
            .state
            .iter()
            .map(|&x| (x as f64 + 0.5) / 4_294_967_296.0)
            .collect();
        // Gray code: the next point flips the direction of the lowest zero bit of the index.
        let c = (!self.index).trailing_zeros() as usize;
        assert!(c < BITS, "more than 2^32 Sobol' points");
        for (x, v) in self.state.iter_mut().zip(&self.directions) {
            *x ^= v[c];
        }
        self.index += 1;
        p
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Integer coordinates k / 2^m of point `i` of the unscrambled sequence.
    fn cells(points: &[Vec<f64>], i: usize, m: i32) -> Vec<i64> {
        points[i]
            .iter()
            .map(|x| (x * 2f64.powi(m)).floor() as i64)
            .collect()
    }

    /// The first points of SciPy 1.17's `qmc.Sobol(d=6, scramble=False)`
    /// (the same Joe–Kuo table, Gray-code order), exactly.
    #[test]
    fn first_points_match_the_reference_implementation() {
        let mut s = SobolSequence::new(6);
        let p: Vec<Vec<f64>> = (0..8).map(|_| s.next_point()).collect();
        let expect = [
            [0, 0, 0, 0, 0, 0],
            [4, 4, 4, 4, 4, 4],
            [6, 2, 2, 2, 6, 6],
            [2, 6, 6, 6, 2, 2],
            [3, 3, 5, 7, 3, 1],
            [7, 7, 1, 3, 7, 5],
            [5, 1, 7, 5, 5, 7],
            [1, 5, 3, 1, 1, 3],
        ];
        for (i, e) in expect.iter().enumerate() {
            assert_eq!(cells(&p, i, 3), e.to_vec(), "point {i}");
        }
    }

    /// Far into the sequence and in high dimensions (SciPy, 40 dimensions,
    /// points 1000 and 1023, dimensions 1, 8, 21, 40, times 2^10).
    #[test]
    fn later_points_and_high_dimensions_match_too() {
        let mut s = SobolSequence::new(40);
        let p: Vec<Vec<f64>> = (0..1024).map(|_| s.next_point()).collect();
        let pick = |i: usize| -> Vec<i64> { [0, 7, 20, 39].iter().map(|&d| cells(&p, i, 10)[d]).collect() };
        assert_eq!(pick(1000), vec![225, 921, 535, 491]);
        assert_eq!(pick(1023), vec![1, 633, 887, 715]);
    }

    /// Scrambled or not, every dimension of the first 2^m points has one
    /// point in each cell of width 2^-m; different seeds give different
    /// points.
    #[test]
    fn scrambling_keeps_the_stratification() {
        for seq in [SobolSequence::new(12), SobolSequence::scrambled(12, 5)] {
            let mut seq = seq;
            let p: Vec<Vec<f64>> = (0..256).map(|_| seq.next_point()).collect();
            for d in 0..12 {
                let mut c: Vec<i64> = (0..256).map(|i| cells(&p, i, 8)[d]).collect();
                c.sort_unstable();
                assert_eq!(c, (0..256).collect::<Vec<i64>>(), "dimension {d}");
            }
        }
        let a = SobolSequence::scrambled(3, 1).next_point();
        let b = SobolSequence::scrambled(3, 2).next_point();
        assert_ne!(a, b);
        assert_eq!(a, SobolSequence::scrambled(3, 1).next_point(), "seeded");
    }
}
