//! The joint trajectory's clearance checks (see [`super`]): once every sample is taken, its
//! links against the object, the fingers against each other and the palm against the object,
//! in chunks of samples on every core — the same least clearances, bit for bit, and the same
//! first collision as checking sample after sample.

use super::{sample_what, Sample, Trajectory};
use crate::hand::model::{HandError, HandModel};
use crate::rotation::Rotation;

/// Where sampling stopped: the fingers solved at the failing sample, at its pose (only their
/// links are checked: sampling stopped before the rest).
pub(super) struct Partial<'a> {
    pub joints: &'a [Vec<f64>],
    pub rotation: Rotation,
    pub position: [f64; 3],
    pub segment: Option<usize>,
}

/// The least clearances of a chunk of samples, or the first collision in it (sample index).
type ChunkClearance = Result<(Vec<f64>, f64, f64), (usize, Box<HandError>)>;

/// Every sample's links against the object, the fingers against each other and the palm
/// against the object ([`HandModel::clearance_below`], [`HandModel::fingers_apart`],
/// [`HandModel::palm_apart_below`]) — in chunks of samples on every core, each keeping its own
/// least values (exact below them), so the least of all and the first collision are those of
/// checking sample after sample. Fills `out`'s clearances or returns that first collision.
pub(super) fn clearances(
    model: &HandModel,
    out: &mut Trajectory,
    partial: Option<Partial<'_>>,
    allowance: &[f64],
) -> Result<(), HandError> {
    use rayon::prelude::*;
    let nf = model.hand.fingers.len();
    let n = out.samples.len();
    let chunk = n.div_ceil(4 * rayon::current_num_threads()).max(16);
    let results: Vec<ChunkClearance> = out
        .samples
        .par_chunks(chunk)
        .enumerate()
        .map(|(c, samples)| {
            let mut least = (vec![f64::INFINITY; nf], f64::INFINITY, f64::INFINITY);
            for (k, x) in samples.iter().enumerate() {
                let what = sample_what(x.segment);
                check_sample(model, x, &what, &mut least, allowance)
                    .map_err(|e| (c * chunk + k, Box::new(e)))?;
            }
            Ok(least)
        })
        .collect();
    // the first collision, in sample order (chunks are in order, each stops at its first)
    let mut first: Option<(usize, Box<HandError>)> = None;
    let mut least = (vec![f64::INFINITY; nf], f64::INFINITY, f64::INFINITY);
    for r in results {
        match r {
            Ok((l, fd, pc)) => {
                least.0.iter_mut().zip(&l).for_each(|(a, b)| *a = a.min(*b));
                least.1 = least.1.min(fd);
                least.2 = least.2.min(pc);
            }
            Err((k, e)) => {
                if first.as_ref().is_none_or(|(j, _)| k < *j) {
                    first = Some((k, e));
                }
            }
        }
    }
    if let Some((_, e)) = first {
        return Err(*e);
    }
    if let Some(p) = partial {
        let what = sample_what(p.segment);
        for (i, th) in p.joints.iter().enumerate() {
            let (d, link) = model.clearance_below(i, th, &p.rotation, p.position, least.0[i]);
            collision(model, i, d, link, &what, allowance[i])?;
        }
    }
    out.clearance = least.0;
    out.finger_distance = least.1;
    out.palm_clearance = least.2;
    Ok(())
}

/// Sample `x`'s checks, in the order sampling made them: each finger's links, the fingers
/// apart, the palm; `least` the chunk's least values so far (lowered here).
fn check_sample(
    model: &HandModel,
    x: &Sample,
    what: &str,
    least: &mut (Vec<f64>, f64, f64),
    allowance: &[f64],
) -> Result<(), HandError> {
    for (i, th) in x.joints.iter().enumerate() {
        let (d, link) = model.clearance_below(i, th, &x.rotation, x.position, least.0[i]);
        collision(model, i, d, link, what, allowance[i])?;
        least.0[i] = least.0[i].min(d);
    }
    let fd = model.fingers_apart(&x.joints, what)?;
    least.1 = least.1.min(fd);
    let pc = model.palm_apart_below(&x.rotation, x.position, least.2, what)?;
    least.2 = least.2.min(pc);
    Ok(())
}

/// A link of finger `i` at distance `d` (inside the object where `d ≤ 0`, beyond
/// `allowance`: [`HandPlan::link_allowance`](crate::hand::HandPlan::link_allowance)): refused,
/// naming it.
fn collision(
    model: &HandModel,
    i: usize,
    d: f64,
    link: String,
    what: &str,
    allowance: f64,
) -> Result<(), HandError> {
    if !crate::hand::plan_rotation::link_inside(d, allowance) {
        return Ok(());
    }
    Err(HandError::Collision {
        finger: model.hand.fingers[i].name.clone(),
        link,
        depth: -d,
        what: what.to_string(),
    })
}
