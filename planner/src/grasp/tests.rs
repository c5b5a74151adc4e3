use super::*;
use std::f64::consts::PI;
use strata_tests::rng::SampleRng;

/// The seed's egg `c(u, v)` and its inward normal.
fn egg(u: f64, v: f64) -> Contact {
    let r = (1.0 + u / PI) * u.cos();
    let p = [r * v.cos(), r * v.sin(), 1.5 * u.sin()];
    let dr = u.cos() / PI - (1.0 + u / PI) * u.sin();
    let cu = [dr * v.cos(), dr * v.sin(), 1.5 * u.cos()];
    let cv = [-r * v.sin(), r * v.cos(), 0.0];
    let n = crate::rotation::cross(cu, cv);
    let l = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
    Contact {
        p,
        n: n.map(|x| x / l),
    }
}

/// Contacts on the unit sphere with normals tilted from the inward radius by up to `tilt`.
fn random_grasp(rng: &mut SampleRng, k: usize, tilt: f64) -> Vec<Contact> {
    (0..k)
        .map(|_| {
            let p = rng.unit();
            let e = rng.unit();
            let t = tilt * rng.next();
            let n = [0, 1, 2].map(|r| -p[r] + t * e[r]);
            let l = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
            Contact {
                p,
                n: n.map(|x| x / l),
            }
        })
        .collect()
}

#[test]
fn egg_equator_reference_value() {
    // DESIGN.md §5: three contacts on the egg's equator, μ* = 2/(3π)
    let contacts: Vec<Contact> = (0..3)
        .map(|k| egg(0.0, k as f64 * 2.0 * PI / 3.0))
        .collect();
    let mu = least_friction(&contacts).unwrap();
    assert!((mu - 2.0 / (3.0 * PI)).abs() < 1e-9, "{mu}");
    let dual = least_friction_dual(&contacts, ContactModel::Point).unwrap();
    assert!((dual - 2.0 / (3.0 * PI)).abs() < 1e-9, "{dual}");
}

#[test]
fn sphere_reference_value_for_every_method_and_scale() {
    for beta in [0.4f64, 0.9, 1.3, 1.5] {
        for (scale, shift) in [(1.0, 0.0), (1e-3, 5.0), (1e3, -2e3)] {
            let contacts: Vec<Contact> = (0..3)
                .map(|k| {
                    let a = k as f64 * 2.0 * PI / 3.0;
                    let p = [beta.sin() * a.cos(), beta.sin() * a.sin(), beta.cos()];
                    Contact {
                        p: p.map(|x| scale * x + shift),
                        n: p.map(|x| -x),
                    }
                })
                .collect();
            let exact = 1.0 / f64::tan(beta);
            let (mu, _) = least_friction_with(&contacts, ContactModel::Point).unwrap();
            let dual = least_friction_dual(&contacts, ContactModel::Point).unwrap();
            for v in [mu, dual] {
                assert!(
                    (v - exact).abs() < 1e-9 * exact.max(1.0),
                    "β {beta}: {v} vs {exact}"
                );
            }
        }
    }
}

#[test]
fn primal_and_dual_agree_and_the_squeeze_certifies() {
    let mut rng = SampleRng::seeded(7);
    let mut seen = [0usize; 2];
    for trial in 0..400 {
        let k = 3 + trial % 3;
        let model = if trial % 2 == 0 {
            ContactModel::Point
        } else {
            ContactModel::Soft { torsion: 0.2 }
        };
        let contacts = random_grasp(&mut rng, k, 1.2);
        let Ok(bounds) = least_friction_bounds(&contacts, model) else {
            continue;
        };
        let mu = bounds.upper;
        seen[(bounds.method != Method::Primal) as usize] += 1;
        let dual = least_friction_dual(&contacts, model).unwrap();
        if bounds.method == Method::Conic {
            // the exact dual search lies inside the cone programs' certified bracket, which
            // is narrow (it is wider than 1e-9 only where the optimum unloads a finger)
            let (lo, hi) = (bounds.lower, bounds.upper);
            assert!(
                lo <= dual * (1.0 + 1e-12) && dual <= hi * (1.0 + 1e-12),
                "{trial}: {dual} outside [{lo}, {hi}]"
            );
            assert!(hi - lo <= 1e-6 * hi.max(1e-3), "{trial}: [{lo}, {hi}]");
        } else {
            assert!(
                (mu - dual).abs() <= 1e-9 * mu.max(1.0),
                "{trial}: {mu} vs {dual}"
            );
        }
        // just above μ* a strictly internal force exists; just below none does
        let above = squeeze(&contacts, model, mu * (1.0 + 1e-5)).unwrap();
        assert!(above.holds(), "{trial}: {above:?}");
        let below = squeeze(&contacts, model, mu * (1.0 - 1e-5)).unwrap();
        assert!(!below.holds(), "{trial}: {below:?}");
        assert!(above.residual < 1e-13);
        let sum: f64 = above.shares(&contacts).iter().sum();
        assert!((sum - 1.0).abs() < 1e-12);
    }
    assert!(seen[0] > 20 && seen[1] > 20, "{seen:?}");
}

#[test]
fn a_finger_that_carries_nothing_still_needs_its_friction() {
    // an antipodal pair along x plus a third finger: any internal force leaves the third
    // finger with zero moment about the pair's line, so its force lies in the plane through
    // that line; tilted out of that plane by α, the third finger needs μ ≥ tan α even though the
    // pair alone needs only its own (zero) friction — the defect of the old primal search
    for alpha in [0.2f64, 0.5, 0.9] {
        let third = [0.0, 1.0, 0.0];
        let n3 = [0.0, -alpha.cos(), alpha.sin()];
        let contacts = [
            Contact {
                p: [1.0, 0.0, 0.0],
                n: [-1.0, 0.0, 0.0],
            },
            Contact {
                p: [-1.0, 0.0, 0.0],
                n: [1.0, 0.0, 0.0],
            },
            Contact { p: third, n: n3 },
        ];
        let mu = least_friction(&contacts).unwrap();
        assert!((mu - alpha.tan()).abs() < 1e-9, "α {alpha}: μ* {mu}");
    }
}

#[test]
fn degenerate_grasps_are_errors() {
    let two = [
        Contact {
            p: [1.0, 0.0, 0.0],
            n: [-1.0, 0.0, 0.0],
        },
        Contact {
            p: [-1.0, 0.0, 0.0],
            n: [1.0, 0.0, 0.0],
        },
    ];
    assert!(matches!(
        least_friction(&two),
        Err(GraspError::RankDeficient(5))
    ));
    // three contacts all pushing the same way: no squeezing internal force
    let same: Vec<Contact> = (0..3)
        .map(|k| {
            let a = k as f64 * 2.0 * PI / 3.0;
            Contact {
                p: [a.cos(), a.sin(), 0.0],
                n: [0.0, 0.0, 1.0],
            }
        })
        .collect();
    assert_eq!(least_friction(&same), Err(GraspError::NoSqueeze));
    assert_eq!(
        least_friction_dual(&same, ContactModel::Point),
        Err(GraspError::NoSqueeze)
    );
    let bad = [
        two[0],
        Contact {
            p: [0.0; 3],
            n: [0.0, 0.0, 2.0],
        },
    ];
    assert!(matches!(
        least_friction(&bad),
        Err(GraspError::NotUnit { index: 2, .. })
    ));
    let nan = [
        two[0],
        Contact {
            p: [f64::NAN, 0.0, 0.0],
            n: [0.0, 0.0, 1.0],
        },
    ];
    assert!(matches!(
        least_friction(&nan),
        Err(GraspError::NotFinite {
            index: 2,
            what: "point"
        })
    ));
    assert_eq!(least_friction(&two[..1]), Err(GraspError::TooFew(1)));
    assert_eq!(
        least_friction_soft(&two, -1.0),
        Err(GraspError::Torsion(-1.0))
    );
}

#[test]
fn balanced_normals_need_no_friction() {
    // two antipodal pairs, not coplanar with each other: rank 6, the normals balance
    let contacts = [
        ([1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]),
        ([-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]),
        ([0.0, 1.0, 0.5], [0.0, -1.0, 0.0]),
        ([0.0, -1.0, 0.5], [0.0, 1.0, 0.0]),
    ]
    .map(|(p, n)| Contact { p, n });
    assert_eq!(rank(&contacts, ContactModel::Point).unwrap(), 6);
    assert!(least_friction(&contacts).unwrap() < 1e-12);
    assert!(squeeze(&contacts, ContactModel::Point, 0.01)
        .unwrap()
        .holds());
}

#[test]
fn soft_fingers_never_need_more_friction() {
    let mut rng = SampleRng::seeded(11);
    for _ in 0..100 {
        let contacts = random_grasp(&mut rng, 3, 1.0);
        if let Ok(point) = least_friction(&contacts) {
            let soft = least_friction_soft(&contacts, 0.3).unwrap();
            assert!(soft <= point * (1.0 + 1e-9), "{soft} > {point}");
        }
    }
}

#[test]
fn soft_contacts_at_one_point_are_refused() {
    // found by the grasp fuzz target (fuzz/regressions/grasp-soft-contacts-at-one-point-*):
    // four soft contacts at the origin with torsion 1e300 were given a μ* though the torsion,
    // a length, had no span to be measured against
    let n: [[f64; 3]; 4] = [
        [0.65, 0.65, -0.39],
        [0.70, 0.08, 0.70],
        [0.69, -0.23, 0.69],
        [-0.46, -0.46, 0.76],
    ];
    let contacts: Vec<Contact> = n
        .iter()
        .map(|v| {
            let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            Contact {
                p: [0.0; 3],
                n: v.map(|x| x / l),
            }
        })
        .collect();
    let e = least_friction_with(&contacts, ContactModel::Soft { torsion: 1e300 }).unwrap_err();
    assert!(matches!(e, GraspError::Scale { .. }), "{e}");
    assert!(matches!(
        least_friction_with(&contacts, ContactModel::Point),
        Err(GraspError::RankDeficient(_))
    ));
}

#[test]
fn certificate_margins_are_the_models_cone_margins() {
    // the squeeze reports each contact's margin in its own (scaled) coordinates; the contact
    // model's cone, applied to the reported object-frame force, must give the same number
    let contacts: Vec<Contact> = [(0.3, 0.2), (0.9, 2.4), (2.0, -1.9), (1.4, -0.1)]
        .map(|(u, v)| egg(u, v))
        .to_vec();
    for model in [ContactModel::Point, ContactModel::Soft { torsion: 0.05 }] {
        for small in [false, true] {
            // the 4-contact point grasp takes the small-grasp path; 12 contacts the conic one
            let cs: Vec<Contact> = if small {
                contacts.clone()
            } else {
                (0..12)
                    .map(|k| egg(0.2 + 0.2 * k as f64, 0.5 * k as f64 - 3.0))
                    .collect()
            };
            let cert = squeeze(&cs, model, 1.0).unwrap();
            for (c, f) in cs.iter().zip(&cert.forces) {
                let m = model.cone_margin(cert.mu, c.n, f.force, f.torsion);
                assert!(
                    (m - f.margin).abs() < 1e-9,
                    "{model:?}: {m} vs {}",
                    f.margin
                );
            }
        }
    }
}
