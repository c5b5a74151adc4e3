//! The 81 grasps the egg plan analyses (`egg_grasps.txt`, recorded from the plan: per contact
//! the point and the inward normal), shared by the grasp bench and the oracle test.

use planner::grasp::Contact;

/// The recorded grasps.
pub fn egg_grasps() -> Vec<Vec<Contact>> {
    include_str!("egg_grasps.txt")
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| {
            let v: Vec<f64> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
            v.chunks(6)
                .map(|c| Contact {
                    p: [c[0], c[1], c[2]],
                    n: [c[3], c[4], c[5]],
                })
                .collect()
        })
        .collect()
}
