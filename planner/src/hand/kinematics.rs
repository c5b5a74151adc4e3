//! Kinematics of a hand's fingers: forward kinematics, the hand Jacobian (the finger blocks of
//! `J_h` in seed eq. 16) and inverse kinematics by damped Newton — the first solution from a
//! warm start, or the branch whose links clear the object most ([`super::clearance`]).

use super::model::{HandError, HandModel};
use crate::rotation::{apply, dot, transpose, Rotation};
use nalgebra::Vector3;

impl HandModel {
    pub(crate) fn base_frame(&self, i: usize) -> (Rotation, [f64; 3]) {
        let f = &self.hand.fingers[i];
        (
            crate::rotation::from_rows(strata_spec::chain::rpy_matrix(f.rpy)),
            f.base,
        )
    }

    /// Forward kinematics of finger `i`: the first link's start (the base, or the first
    /// joint of a chain on a shared palm), link points and tip in the world.
    pub fn forward(&self, i: usize, theta: &[f64]) -> Vec<[f64; 3]> {
        let (r, b) = self.base_frame(i);
        let k = self.hand.fingers[i].kinematics;
        let mut o = vec![0.0; 3 * (self.hand.kinematics[k].links + 1)];
        self.geometry
            .chain_points(k, theta, self.surface.params(), &mut o);
        std::iter::once(&self.roots[k][..])
            .chain(o.chunks(3))
            .map(|p| {
                let w = apply(&r, [p[0], p[1], p[2]]);
                [b[0] + w[0], b[1] + w[1], b[2] + w[2]]
            })
            .collect()
    }

    /// Inverse kinematics of finger `i` for a world target, by damped Newton from `guess`
    /// (then from the spec's `guess` and a fixed set of starts): the first solution within the
    /// joint limits, or why the target is unreachable.
    pub fn inverse(
        &self,
        i: usize,
        target: [f64; 3],
        guess: Option<&[f64]>,
        what: &str,
    ) -> Result<Vec<f64>, HandError> {
        let mut found = self.ik_search(i, target, guess, false, what)?;
        Ok(found.swap_remove(0))
    }

    /// Inverse kinematics of finger `i` for a command under feedback: the solution of
    /// [`HandModel::inverse`] where the target is reachable within the joint limits, else the
    /// tip position nearest the target that the finger reaches within them — what a position
    /// servo sent past its limit does, it stops there — by projected damped Newton from
    /// `guess` (every step clamped to the limits; a joint held at a bound that the step
    /// pushes further out).
    pub fn inverse_within_limits(
        &self,
        i: usize,
        target: [f64; 3],
        guess: &[f64],
        what: &str,
    ) -> Result<Vec<f64>, HandError> {
        match self.inverse(i, target, Some(guess), what) {
            Err(HandError::JointLimit { .. } | HandError::Unreachable { .. }) => {
                Ok(self.clamped_ik(i, target, guess.to_vec()))
            }
            found => found,
        }
    }

    /// Inverse kinematics of finger `i` for a world target that keeps the finger out of the
    /// object at orientation `r` and position `p`: of the solutions of every start tried
    /// within the joint limits, the one whose links clear the object most
    /// ([`HandModel::clearance`]) — or [`HandError::Collision`] when every one enters it. A spec
    /// pins a branch by joint `limits` that exclude the others.
    pub fn inverse_clear(
        &self,
        i: usize,
        target: [f64; 3],
        r: &Rotation,
        p: [f64; 3],
        what: &str,
    ) -> Result<Vec<f64>, HandError> {
        let found = self.ik_search(i, target, None, true, what)?;
        let scored: Vec<(f64, String, Vec<f64>)> = found
            .into_iter()
            .map(|th| {
                let (d, link) = self.clearance(i, &th, r, p);
                (d, link, th)
            })
            .collect();
        let most = scored.iter().map(|s| s.0).fold(f64::NEG_INFINITY, f64::max);
        // of the solutions that clear it most (one configuration may have several joint
        // vectors, e.g. t1 + π with the other joints negated), the nearest the spec's guess
        let guess = self.hand.fingers[i].guess.clone();
        let far = |th: &[f64]| -> f64 {
            guess
                .as_ref()
                .map_or(0.0, |g| g.iter().zip(th).map(|(a, b)| (a - b).abs()).sum())
        };
        let (d, link, th) = scored
            .into_iter()
            .filter(|s| s.0 >= most - 1e-9)
            .min_by(|a, b| far(&a.2).total_cmp(&far(&b.2)))
            .expect("ik_search returns a solution or an error");
        if d > 0.0 {
            return Ok(th);
        }
        Err(HandError::Collision {
            finger: self.hand.fingers[i].name.clone(),
            link,
            depth: -d,
            what: what.into(),
        })
    }

    /// The solutions of the starts (warm start, spec guess, a fixed grid) within the joint
    /// limits: only the first unless `all`; never empty (an error says why).
    fn ik_search(
        &self,
        i: usize,
        target: [f64; 3],
        guess: Option<&[f64]>,
        all: bool,
        what: &str,
    ) -> Result<Vec<Vec<f64>>, HandError> {
        let f = &self.hand.fingers[i];
        let nj = self.hand.kinematics[f.kinematics].joints.len();
        let mut starts: Vec<Vec<f64>> = guess.map(|g| g.to_vec()).into_iter().collect();
        starts.extend(f.guess.clone());
        for k in 0..3usize.pow(nj.min(4) as u32) {
            starts.push(
                (0..nj)
                    .map(|j| [0.4, 1.2, -0.8][(k / 3usize.pow(j.min(3) as u32)) % 3])
                    .collect(),
            );
        }
        let mut best = (f64::INFINITY, vec![0.0; nj]);
        let limits = self.hand.kinematics[f.kinematics].limits.as_deref();
        let mut outside: Option<(usize, f64)> = None;
        let mut found: Vec<Vec<f64>> = Vec::new();
        for s in starts {
            let (res, th) = self.newton_ik(i, target, s);
            if res < 1e-11 {
                match limits
                    .and_then(|l| th.iter().zip(l).position(|(t, b)| *t < b[0] || *t > b[1]))
                {
                    None => {
                        let same = |o: &Vec<f64>| {
                            o.iter().zip(&th).all(|(a, b)| {
                                let d = (a - b).rem_euclid(std::f64::consts::TAU);
                                d.min(std::f64::consts::TAU - d) < 1e-6
                            })
                        };
                        if !found.iter().any(same) {
                            found.push(th);
                        }
                        if !all {
                            break;
                        }
                    }
                    Some(j) => {
                        outside.get_or_insert((j, th[j]));
                    }
                }
                continue;
            }
            if res < best.0 {
                best = (res, th);
            }
        }
        if !found.is_empty() {
            return Ok(found);
        }
        if let (Some((j, value)), Some(l)) = (outside, limits) {
            return Err(HandError::JointLimit {
                finger: f.name.clone(),
                joint: self.hand.kinematics[f.kinematics].joints[j].clone(),
                value,
                limits: l[j],
                what: what.into(),
            });
        }
        let b = f.base;
        Err(HandError::Unreachable {
            finger: f.name.clone(),
            what: what.into(),
            target,
            distance: (Vector3::from(target) - Vector3::from(b)).norm(),
            residual: best.0,
        })
    }

    /// The hand Jacobian of finger `i` at joint angles `theta`: `∂(fingertip, world)/∂θ`, a
    /// 3 × (joints) matrix (the finger's block of `J_h` in seed eq. 16).
    pub fn hand_jacobian(&self, i: usize, theta: &[f64]) -> nalgebra::DMatrix<f64> {
        let (r, _) = self.base_frame(i);
        let k = self.hand.fingers[i].kinematics;
        let nj = theta.len();
        let mut jv = vec![0.0; 3 * nj];
        self.geometry
            .tip_jacobian(k, theta, self.surface.params(), &mut jv);
        let local = nalgebra::DMatrix::from_column_slice(3, nj, &jv);
        let rm = *r.matrix();
        nalgebra::DMatrix::from_fn(3, nj, |a, c| {
            (0..3).map(|b| rm[(a, b)] * local[(b, c)]).sum()
        })
    }

    /// A world target in finger `i`'s base frame (where its chain's points are).
    fn in_base(&self, i: usize, target: [f64; 3]) -> [f64; 3] {
        let (r, b) = self.base_frame(i);
        apply(
            &transpose(&r),
            (Vector3::from(target) - Vector3::from(b)).into(),
        )
    }

    fn newton_ik(&self, i: usize, target: [f64; 3], mut th: Vec<f64>) -> (f64, Vec<f64>) {
        let local = self.in_base(i, target);
        let k = self.hand.fingers[i].kinematics;
        let nj = th.len();
        let centre = self.limit_centre(k, nj);
        let mut o = vec![0.0; 3 * (self.hand.kinematics[k].links + 1)];
        let mut jv = vec![0.0; 3 * nj];
        let mut res = f64::INFINITY;
        for _ in 0..60 {
            self.geometry
                .chain_points(k, &th, self.surface.params(), &mut o);
            let tip = &o[o.len() - 3..];
            let e: [f64; 3] = (Vector3::from(local) - Vector3::from_column_slice(tip)).into();
            res = dot(e, e).sqrt();
            self.geometry
                .tip_jacobian(k, &th, self.surface.params(), &mut jv);
            let j = nalgebra::DMatrix::from_column_slice(3, nj, &jv);
            let null = centre.as_ref().map(|c| null_step(&j, &th, c));
            let null_norm = null.as_ref().map_or(0.0, |n| n.norm());
            if res < 1e-13 && null_norm < 1e-7 {
                break;
            }
            let jt = j.transpose();
            let lambda = 1e-6 + 1e-3 * res.min(1.0);
            let a = &j * &jt + nalgebra::DMatrix::identity(3, 3) * lambda;
            let Some(y) = a.lu().solve(&nalgebra::DVector::from_column_slice(&e)) else {
                break;
            };
            let mut step = jt * y;
            if let Some(n) = null {
                step += n;
            }
            let sn = step.norm();
            let scale = if sn > 0.5 { 0.5 / sn } else { 1.0 };
            th.iter_mut()
                .zip(step.iter())
                .for_each(|(t, d)| *t += scale * d);
        }
        (res, th)
    }

    /// Damped Newton on `‖target − tip(θ)‖` with `θ` kept within the joint limits (see
    /// [`HandModel::inverse_within_limits`]).
    fn clamped_ik(&self, i: usize, target: [f64; 3], mut th: Vec<f64>) -> Vec<f64> {
        let local = self.in_base(i, target);
        let k = self.hand.fingers[i].kinematics;
        let nj = th.len();
        let limits = self.hand.kinematics[k].limits.clone().unwrap_or_default();
        let clamp = |th: &mut [f64]| {
            th.iter_mut()
                .zip(&limits)
                .for_each(|(t, l)| *t = t.clamp(l[0], l[1]));
        };
        clamp(&mut th);
        let mut o = vec![0.0; 3 * (self.hand.kinematics[k].links + 1)];
        let mut jv = vec![0.0; 3 * nj];
        for _ in 0..60 {
            self.geometry
                .chain_points(k, &th, self.surface.params(), &mut o);
            let tip = &o[o.len() - 3..];
            let e = Vector3::from(local) - Vector3::from_column_slice(tip);
            if e.norm() < 1e-13 {
                break;
            }
            self.geometry
                .tip_jacobian(k, &th, self.surface.params(), &mut jv);
            let mut j = nalgebra::DMatrix::from_column_slice(3, nj, &jv);
            // a joint at a bound that the descent direction Jᵀe pushes past it is held
            let g = j.transpose() * nalgebra::DVector::from_column_slice(e.as_slice());
            for (c, l) in limits.iter().enumerate() {
                if (th[c] <= l[0] && g[c] < 0.0) || (th[c] >= l[1] && g[c] > 0.0) {
                    j.column_mut(c).fill(0.0);
                }
            }
            let jt = j.transpose();
            let lambda = 1e-6 + 1e-3 * e.norm().min(1.0);
            let a = &j * &jt + nalgebra::DMatrix::identity(3, 3) * lambda;
            let Some(y) = a
                .lu()
                .solve(&nalgebra::DVector::from_column_slice(e.as_slice()))
            else {
                break;
            };
            let step = jt * y;
            let sn = step.norm();
            if sn < 1e-15 {
                break;
            }
            let scale = if sn > 0.5 { 0.5 / sn } else { 1.0 };
            th.iter_mut()
                .zip(step.iter())
                .for_each(|(t, d)| *t += scale * d);
            clamp(&mut th);
        }
        th
    }

    /// The posture of finger `i` at `theta`: its least distance to a joint limit (`∞` without
    /// limits) and its manipulability `√det(J Jᵀ)` (the volume of the tip's velocity
    /// ellipsoid per unit joint speed; 0 at a singularity).
    pub fn posture(&self, i: usize, theta: &[f64]) -> (f64, f64) {
        let k = self.hand.fingers[i].kinematics;
        let limits = self.hand.kinematics[k].limits.as_deref().unwrap_or(&[]);
        let margin = theta
            .iter()
            .zip(limits)
            .map(|(q, l)| (q - l[0]).min(l[1] - q))
            .fold(f64::INFINITY, f64::min);
        let j = self.hand_jacobian(i, theta);
        let m = (&j * j.transpose()).determinant().max(0.0).sqrt();
        (margin, m)
    }

    /// The centre of chain `k`'s joint limits, for a redundant finger (more than the three
    /// joints its contact point needs) that has limits; `None` otherwise (no null space to use).
    fn limit_centre(&self, k: usize, nj: usize) -> Option<Vec<f64>> {
        let limits = self.hand.kinematics[k].limits.as_ref()?;
        (nj > 3).then(|| limits.iter().map(|l| 0.5 * (l[0] + l[1])).collect())
    }
}

/// The step of a redundant finger's inverse kinematics in the null space of its tip Jacobian
/// `J` (3 × n), toward the centre of its limits: `N g` with `N = I − J⁺J` and
/// `g = NULL_GAIN (θ_c − θ)` — the posture drifts to the middle of its range while the tip,
/// to first order, stays (continuous along the motion: each solve starts from the last).
fn null_step(j: &nalgebra::DMatrix<f64>, th: &[f64], centre: &[f64]) -> nalgebra::DVector<f64> {
    let n = th.len();
    let g = nalgebra::DVector::from_iterator(
        n,
        th.iter().zip(centre).map(|(t, c)| NULL_GAIN * (c - t)),
    );
    let Some(pinv) = j.clone().pseudo_inverse(1e-12).ok() else {
        return nalgebra::DVector::zeros(n);
    };
    let proj = nalgebra::DMatrix::identity(n, n) - pinv * j;
    proj * g
}

/// The gain of [`null_step`] (per Newton iteration, on radians or lengths).
const NULL_GAIN: f64 = 0.5;

impl HandModel {
    /// The torques with which finger `i` at `theta` presses `force` (world) on the object at
    /// its contact, where the object's outward normal is `normal` (world): `τ = J_cᵀ f` with
    /// `J_c` the Jacobian of the fingertip's material point at the contact, `c = t − r n` on a
    /// tip of radius `r` — the tip centre's `J(θ)` (seed eq. 16's finger block) and the distal
    /// link's turn, `J_c = J − [c − t]_× J_ω`, so
    ///
    /// `τ = J(θ)ᵀ f + J_ω(θ)ᵀ ((c − t) × f)`,
    ///
    /// the second term the moment of the force's tangential part about the tip's centre
    /// ([`Self::angular_jacobian`]; zero for a point finger or one given by tip expressions,
    /// whose tip translates). On soft servos it matters: the Allegro's ball, carried by
    /// friction at its fingertips, sank 0.3 mm at every finger lift without it (BENCHMARKS.md,
    /// "The Allegro on its maker's servos").
    pub fn joint_torques(
        &self,
        i: usize,
        theta: &[f64],
        force: [f64; 3],
        normal: [f64; 3],
    ) -> Vec<f64> {
        let j = self.hand_jacobian(i, theta);
        let mut tau: Vec<f64> = (0..j.ncols())
            .map(|c| (0..3).map(|r| j[(r, c)] * force[r]).sum())
            .collect();
        let r = self.hand.fingers[i].radius;
        if r > 0.0 {
            if let Some(omega) = self.angular_jacobian(i, theta) {
                let arm = normal.map(|v| -r * v);
                let moment = crate::rotation::cross(arm, force);
                for (t, w) in tau.iter_mut().zip(&omega) {
                    *t += (0..3).map(|k| w[k] * moment[k]).sum::<f64>();
                }
            }
        }
        tau
    }
}
