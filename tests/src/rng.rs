//! The project's one test RNG: deterministic samples from proptest's ChaCha generator, seeded
//! by a number, so a failing sample is reproduced from its seed alone.
//!
//! ```
//! use strata_tests::rng::SampleRng;
//! let (mut a, mut b) = (SampleRng::seeded(7), SampleRng::seeded(7));
//! assert_eq!(a.next(), b.next());
//! let u = a.unit();
//! assert!((u[0] * u[0] + u[1] * u[1] + u[2] * u[2] - 1.0).abs() < 1e-15);
//! ```

use proptest::prelude::Rng;
use proptest::test_runner::{RngAlgorithm, TestRng};

/// Seeded samples: uniform in `[0, 1)`, in `[−1, 1)`, and unit vectors.
pub struct SampleRng(TestRng);

impl SampleRng {
    /// The generator of `seed` (ChaCha keyed by the seed's little-endian bytes).
    pub fn seeded(seed: u64) -> SampleRng {
        let mut bytes = [0u8; 32];
        bytes[..8].copy_from_slice(&seed.to_le_bytes());
        SampleRng(TestRng::from_seed(RngAlgorithm::ChaCha, &bytes))
    }

    /// Uniform in `[0, 1)`, 53 random bits.
    #[allow(clippy::should_implement_trait)]
    pub fn next(&mut self) -> f64 {
        (self.0.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// `n` samples uniform in `[−1, 1)`.
    pub fn symmetric(&mut self, n: usize) -> Vec<f64> {
        (0..n).map(|_| self.next() * 2.0 - 1.0).collect()
    }

    /// A unit vector, uniform on the sphere (rejection from the cube, shell 0.1 < r < 1).
    pub fn unit(&mut self) -> [f64; 3] {
        loop {
            let v = [0, 1, 2].map(|_| 2.0 * self.next() - 1.0);
            let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            if l > 0.1 && l < 1.0 {
                return v.map(|x| x / l);
            }
        }
    }
}
