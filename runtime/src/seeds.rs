//! Seed derivation: each trial's generator comes from the campaign seed and
//! the trial index alone (ChaCha8, one stream per trial), so any trial can be
//! rerun by itself and results do not depend on scheduling.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// The generator of trial `index` of a campaign seeded with `seed`.
pub fn trial_rng(seed: u64, index: u64) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(index);
    rng
}
