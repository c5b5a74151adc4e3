//! The stratified system of a hand (see [`super::spec`]): object pose and fingertips in the
//! object's tubular chart; the bottom stratum with every finger in contact, one stratum per
//! lifted finger.

use super::spec::Hand;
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
            // ½(ω + ω × q + (q·ω) q) for ω = e_w
            let q = ["q1", "q2", "q3"];
            let mut comp = vec!["0".to_string(); n];
            for i in 0..3 {
                let mut terms = Vec::new();
                if i == w {
                    terms.push("0.5".to_string());
                }
                // (e_w × q)_i = −ε_{i j w} q_j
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
                    terms.push(format!("{} * {}", -0.5 * sign, q[j]));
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
        b.build()
    }
}
