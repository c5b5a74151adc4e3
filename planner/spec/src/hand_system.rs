//! The stratified system of a hand (see [`crate::hand_spec`]): object pose and fingertips in the
//! object's tubular chart; the bottom stratum with every finger in contact, one stratum per
//! lifted finger.
//!
//! **Object.** `p` and the Cayley coordinates `q` of `R = R_0 cay(q)`; the fields `tx, ty, tz`
//! translate it, `rx, ry, rz` turn it at unit body angular velocity (`Ṙ = R ω̂`,
//! `q̇ = ½(ω + q × ω + (q·ω) q)`, the same for every chart centre `R_0`).
//!
//! **Rolling fingertips.** A fingertip of radius `r > 0` is a sphere of centre `c + r n`
//! touching the object at `c(u, v)`. While the object turns under it at `ω` (object frame) and
//! the finger's centre moves with the object's material point at the contact (no slip), the
//! contact moves on the object (Montana's contact kinematics for a sphere that translates):
//! `(c_u + r n_u) u̇ + (c_v + r n_v) v̇ = −r ω × n`, solved by its normal equations; these
//! `(u̇, v̇)` are the `u_i, v_i` components of `rx, ry, rz`. With `r = 0` they vanish and the
//! contacts stay put, point fingers exactly.

use crate::hand_spec::Hand;
use lie_core::expr::{Id, Pool};
use lie_core::system::{SpecError, System, SystemBuilder};

impl Hand {
    /// Index of the first state of finger `i` (`u_i`; then `v_i`, `h_i`).
    pub fn finger_state(i: usize) -> usize {
        6 + 3 * i
    }

    /// The stratified system of the hand (see the module docs): the bottom stratum with every
    /// finger in contact, and one stratum per finger with that finger lifted.
    pub fn system(&self) -> Result<System, SpecError> {
        let mut states: Vec<String> = ["px", "py", "pz", "q1", "q2", "q3"]
            .map(String::from)
            .to_vec();
        for f in &self.fingers {
            for s in ["u", "v", "h"] {
                states.push(format!("{s}_{}", f.name));
            }
        }
        let n = states.len();
        let unit = |i: usize| -> Vec<String> {
            (0..n)
                .map(|k| if k == i { "1" } else { "0" }.to_string())
                .collect()
        };
        let rot = |w: usize| -> Vec<String> {
            // ½(ω + q × ω + (q·ω) q) for ω = e_w: the Cayley chart R = R_0 cay(q) under the
            // body angular velocity ω (Ṙ = R ω̂), the same for every R_0
            let q = ["q1", "q2", "q3"];
            let mut comp = vec!["0".to_string(); n];
            for i in 0..3 {
                let mut terms = Vec::new();
                if i == w {
                    terms.push("0.5".to_string());
                }
                // (q × e_w)_i = ε_{i j w} q_j
                let (j, sign) = match (i, w) {
                    (0, 1) => (2, -1.0),
                    (0, 2) => (1, 1.0),
                    (1, 0) => (2, 1.0),
                    (1, 2) => (0, -1.0),
                    (2, 0) => (1, -1.0),
                    (2, 1) => (0, 1.0),
                    _ => (usize::MAX, 0.0),
                };
                if j != usize::MAX {
                    terms.push(format!("{} * {}", 0.5 * sign, q[j]));
                }
                terms.push(format!("0.5 * {} * {}", q[w], q[i]));
                comp[3 + i] = terms.join(" + ");
            }
            comp
        };
        let contacts: Vec<String> = self
            .fingers
            .iter()
            .map(|f| format!("contact_{}", f.name))
            .collect();
        let mut b = SystemBuilder::new(&self.name)
            .source(&format!("hand `{}`", self.name))
            .states(states.clone());
        for (p, v) in &self.params {
            b = b.param(p, *v);
        }
        for (i, c) in contacts.iter().enumerate() {
            b = b.constraint(c, &states[Self::finger_state(i) + 2]);
        }
        let mut bottom = Vec::new();
        for (k, name) in ["tx", "ty", "tz"].iter().enumerate() {
            bottom.push((name.to_string(), unit(k)));
        }
        for (k, name) in ["rx", "ry", "rz"].iter().enumerate() {
            bottom.push((name.to_string(), rot(k)));
        }
        b = b.stratum(contacts.clone(), bottom);
        for (i, f) in self.fingers.iter().enumerate() {
            let s0 = Self::finger_state(i);
            let others: Vec<String> = contacts
                .iter()
                .enumerate()
                .filter(|&(j, _)| j != i)
                .map(|(_, c)| c.clone())
                .collect();
            b = b.stratum(
                others,
                vec![
                    (format!("lift_{}", f.name), unit(s0 + 2)),
                    (format!("slide_u_{}", f.name), unit(s0)),
                    (format!("slide_v_{}", f.name), unit(s0 + 1)),
                ],
            );
        }
        let mut sys = b.build()?;
        if self.fingers.iter().any(|f| f.radius > 0.0) {
            self.add_rolling(&mut sys)?;
        }
        Ok(sys)
    }

    /// Add the rolling of every fingertip to the rotation fields of the bottom stratum (module
    /// docs).
    fn add_rolling(&self, sys: &mut System) -> Result<(), SpecError> {
        let params: Vec<String> = sys.params().iter().map(|p| p.0.clone()).collect();
        // a point finger (radius 0) does not roll: its contact rates stay zero
        for i in (0..self.fingers.len()).filter(|&i| self.fingers[i].radius > 0.0) {
            let su = Self::finger_state(i);
            let rolled = self.finger_rolling(sys, i, &params)?;
            for (w, (udot, vdot)) in rolled.into_iter().enumerate() {
                let field = &mut sys.strata_mut()[0].fields[3 + w].field.0;
                field[su] = udot;
                field[su + 1] = vdot;
            }
        }
        if sys.pool().exhausted() {
            return Err(self.rolling_error(
                "the rolling fingertips' fields exceed the expression budget".into(),
            ));
        }
        Ok(())
    }

    /// Finger `i`'s contact rates `(u̇, v̇)` under each object rotation input `w`: with `a =
    /// c_u + r n_u`, `b = c_v + r n_v` the tip's tangents, the least-squares solution of
    /// `a u̇ + b v̇ = −r e_w × n` (the normal equations' 2 × 2 system by Cramer's rule).
    fn finger_rolling(
        &self,
        sys: &mut System,
        i: usize,
        params: &[String],
    ) -> Result<Vec<(Id, Id)>, SpecError> {
        let n = sys.states().len();
        let p = sys.param_values();
        let r = self.fingers[i].radius;
        let su = Self::finger_state(i);
        // the surface over this finger's (u_i, v_i)
        let mut local = vec![String::new(); n];
        local[su] = "u".into();
        local[su + 1] = "v".into();
        let pool = sys.pool_mut();
        let mut c = Vec::with_capacity(3);
        for (k, text) in self.surface.iter().enumerate() {
            c.push(
                lie_core::parse::parse_expr(pool, text, &local, params).map_err(|e| {
                    self.rolling_error(format!("object surface, component {}: {e}", k + 1))
                })?,
            );
        }
        let (ds_u, ds_v) = (su as u32, su as u32 + 1);
        let cu: Vec<Id> = c.iter().map(|&e| pool.diff(e, ds_u)).collect();
        let cv: Vec<Id> = c.iter().map(|&e| pool.diff(e, ds_v)).collect();
        let raw = cross(pool, &cu, &cv);
        // outward: against the centroid of surface samples, as the numeric model decides
        let sign = outward(pool, &c, &raw, su, &self.u_range, &p, n);
        let nrm = self.unit_normal(pool, &raw, sign)?;
        let rr = lie_core::Rational::from_f64_exact(r)
            .ok_or_else(|| self.rolling_error(format!("radius {r} is not finite")))?;
        let rr = pool.num(rr);
        let tangent = |pool: &mut Pool, cd: &[Id], ds: u32| -> Vec<Id> {
            (0..3)
                .map(|k| {
                    let d = pool.diff(nrm[k], ds);
                    let t = pool.mul(rr, d);
                    pool.add(cd[k], t)
                })
                .collect()
        };
        let a = tangent(pool, &cu, ds_u);
        let b = tangent(pool, &cv, ds_v);
        let (aa, ab, bb) = (dot(pool, &a, &a), dot(pool, &a, &b), dot(pool, &b, &b));
        let det = {
            let x = pool.mul(aa, bb);
            let y = pool.mul(ab, ab);
            pool.sub(x, y)
        };
        let mut rolled = Vec::with_capacity(3);
        for w in 0..3 {
            // −r e_w × n
            let mut e = [pool.int(0), pool.int(0), pool.int(0)];
            e[w] = pool.int(1);
            let en = cross(pool, &e, &nrm);
            let rhs: Vec<Id> = en
                .iter()
                .map(|&x| {
                    let t = pool.mul(rr, x);
                    pool.neg(t)
                })
                .collect();
            let (ar, br) = (dot(pool, &a, &rhs), dot(pool, &b, &rhs));
            let num_u = {
                let x = pool.mul(bb, ar);
                let y = pool.mul(ab, br);
                pool.sub(x, y)
            };
            let num_v = {
                let x = pool.mul(aa, br);
                let y = pool.mul(ab, ar);
                pool.sub(x, y)
            };
            let udot = pool.div(num_u, det);
            let vdot = pool.div(num_v, det);
            let (Some(udot), Some(vdot)) = (udot, vdot) else {
                return Err(self.rolling_error("the rolling equations are singular".into()));
            };
            rolled.push((udot, vdot));
        }
        Ok(rolled)
    }

    /// The outward unit normal `sign · raw / |raw|`.
    fn unit_normal(&self, pool: &mut Pool, raw: &[Id], sign: f64) -> Result<Vec<Id>, SpecError> {
        let len2 = dot(pool, raw, raw);
        let half = lie_core::Rational::new(-1, 2);
        let inv = pool
            .pow_rational(len2, &half)
            .ok_or_else(|| self.rolling_error("the normal's length has no power −1/2".into()))?;
        let k = pool.int(sign as i64);
        let scale = pool.mul(inv, k);
        Ok(raw.iter().map(|&e| pool.mul(e, scale)).collect())
    }
}

impl Hand {
    fn rolling_error(&self, message: String) -> SpecError {
        SpecError {
            file: format!("hand `{}`", self.name),
            location: "contact radius (rolling fingertips)".into(),
            message,
        }
    }
}

fn cross(pool: &mut Pool, a: &[Id], b: &[Id]) -> Vec<Id> {
    (0..3)
        .map(|k| {
            let (i, j) = ((k + 1) % 3, (k + 2) % 3);
            let x = pool.mul(a[i], b[j]);
            let y = pool.mul(a[j], b[i]);
            pool.sub(x, y)
        })
        .collect()
}

fn dot(pool: &mut Pool, a: &[Id], b: &[Id]) -> Id {
    let t: Vec<Id> = (0..3).map(|k| pool.mul(a[k], b[k])).collect();
    pool.sum(&t)
}

/// +1 when `c_u × c_v` (`raw`) points away from the centroid of surface samples, else −1
/// ([`crate::surface::outward_sign`] over the one grid).
fn outward(
    pool: &Pool,
    c: &[Id],
    raw: &[Id],
    su: usize,
    u_range: &[f64; 2],
    p: &[f64],
    n: usize,
) -> f64 {
    let mut x = vec![0.0; n];
    let at = |x: &[f64], e: &[Id]| {
        let v: Vec<f64> = e.iter().map(|&e| pool.eval(e, x, p)).collect();
        [v[0], v[1], v[2]]
    };
    let samples: Vec<_> = crate::uv_grid::uv_grid(*u_range, 9, 12, crate::uv_grid::Rows::Centres)
        .map(|(u, v)| {
            (x[su], x[su + 1]) = (u, v);
            (at(&x, c).into(), at(&x, raw).into())
        })
        .collect();
    crate::surface::outward_sign(&samples).0
}
