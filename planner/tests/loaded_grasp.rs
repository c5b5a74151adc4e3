//! Loaded grasps (issue 26, item 2): the contact forces that carry a load with the largest
//! least friction margin at a given squeeze, and the least squeeze that carries it — checked
//! against statics recomputed here, the analytic symmetric grasp, the unloaded squeeze, the
//! squeeze-plus-pseudo-inverse distribution it replaces, and perturbations along the internal
//! forces (none may raise the least margin of an optimum).

use planner::grasp::{
    least_friction_loaded, least_friction_loaded_above, least_squeeze, loaded_squeeze, squeeze,
    Contact, ContactModel, FrictionSearch, GraspError, Wrench,
};
use strata_tests::rng::SampleRng;

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn uniform(rng: &mut SampleRng, a: f64, b: f64) -> f64 {
    a + (b - a) * rng.next()
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Four contacts on the egg-like ellipsoid (semi-axes 1, 1, 1.4), jittered.
fn grasp(rng: &mut SampleRng) -> Vec<Contact> {
    (0..4)
        .map(|k| {
            let az = k as f64 * std::f64::consts::FRAC_PI_2 + 0.3 * uniform(rng, -1.0, 1.0);
            let el = 0.4 * uniform(rng, -1.0, 1.0) + if k % 2 == 0 { 0.3 } else { -0.3 };
            let (a, b, c) = (1.0, 1.0, 1.4);
            let p = [
                a * el.cos() * az.cos(),
                b * el.cos() * az.sin(),
                c * el.sin(),
            ];
            let g = [p[0] / (a * a), p[1] / (b * b), p[2] / (c * c)];
            let l = dot(g, g).sqrt();
            Contact {
                p,
                n: g.map(|v| -v / l),
            }
        })
        .collect()
}

/// Margin `μ f_n − ‖f_t‖` of a point-contact force, recomputed.
fn margin(f: [f64; 3], n: [f64; 3], mu: f64) -> f64 {
    let fn_ = dot(f, n);
    let t = [0, 1, 2].map(|r| f[r] - fn_ * n[r]);
    mu * fn_ - dot(t, t).sqrt()
}

/// Unit internal forces (`ker G`) that keep the total normal force: a basis of `ker G` from
/// the SVD, then the part of it orthogonal to the normal-sum functional.
fn internal_directions(c: &[Contact]) -> Vec<Vec<f64>> {
    let g = planner::grasp::grasp_map(c);
    // ker G: the eigenvectors of GᵀG of eigenvalue 0
    let eig = (g.transpose() * &g).symmetric_eigen();
    let k = 3 * c.len();
    let basis: Vec<Vec<f64>> = (0..k)
        .filter(|&j| eig.eigenvalues[j].abs() < 1e-10)
        .map(|j| eig.eigenvectors.column(j).iter().copied().collect())
        .collect();
    assert_eq!(basis.len(), k - 6);
    let normal_sum = |v: &[f64]| -> f64 {
        (0..c.len())
            .map(|i| dot([v[3 * i], v[3 * i + 1], v[3 * i + 2]], c[i].n))
            .sum()
    };
    let a: Vec<f64> = basis.iter().map(|v| normal_sum(v)).collect();
    let na = a.iter().map(|x| x * x).sum::<f64>().sqrt();
    // Gram–Schmidt of the basis against the direction `a` in the basis' coordinates
    let mut out: Vec<Vec<f64>> = Vec::new();
    for (j, _) in basis.iter().enumerate() {
        let mut e = vec![0.0; basis.len()];
        e[j] = 1.0;
        let along: f64 = a[j] / (na * na);
        (0..e.len()).for_each(|m| e[m] -= along * a[m]);
        for o in &out {
            let d: f64 = e.iter().zip(o).map(|(x, y)| x * y).sum();
            (0..e.len()).for_each(|m| e[m] -= d * o[m]);
        }
        let l = e.iter().map(|x| x * x).sum::<f64>().sqrt();
        if l > 1e-6 {
            out.push(e.iter().map(|x| x / l).collect());
        }
    }
    out.iter()
        .map(|e| {
            let v: Vec<f64> = (0..k)
                .map(|col| (0..basis.len()).map(|m| e[m] * basis[m][col]).sum())
                .collect();
            assert!(normal_sum(&v).abs() < 1e-12);
            v
        })
        .collect()
}

/// The forces the planner used to carry a load with: least in `Σ ‖f_i‖² / w_i` among those
/// balancing it about the origin, `f = W Gᵀ (G W Gᵀ)⁻¹ (−F, 0)`.
fn least_norm_load(tips: &[[f64; 3]], weights: &[f64], load: [f64; 3]) -> Vec<[f64; 3]> {
    let c: Vec<Contact> = tips
        .iter()
        .map(|p| Contact {
            p: *p,
            n: [1.0, 0.0, 0.0],
        })
        .collect();
    let g = planner::grasp::grasp_map(&c);
    let mut gw = g.clone();
    for col in 0..gw.ncols() {
        let w = weights[col / 3];
        gw.column_mut(col).scale_mut(w);
    }
    let m = &gw * g.transpose();
    let rhs = nalgebra::DVector::from_vec(vec![-load[0], -load[1], -load[2], 0.0, 0.0, 0.0]);
    let y = m.lu().solve(&rhs).unwrap();
    let f = gw.transpose() * y;
    (0..tips.len())
        .map(|i| [f[3 * i], f[3 * i + 1], f[3 * i + 2]])
        .collect()
}

#[test]
fn the_symmetric_grasp_carries_its_weight_evenly() {
    let contacts: Vec<Contact> = (0..3)
        .map(|k| {
            let a = k as f64 * 2.0 * std::f64::consts::PI / 3.0;
            Contact {
                p: [2.0 * a.cos(), 2.0 * a.sin(), 0.5],
                n: [-a.cos(), -a.sin(), 0.0],
            }
        })
        .collect();
    // the weight 0.9 along −z, its moment about the frame origin (the point (0, 0, 0.5) on its
    // line of action is the contacts' centroid)
    let force = [0.0, 0.0, -0.9];
    let load = Wrench {
        force,
        moment: cross([0.0, 0.0, 0.5], force),
    };
    for model in [ContactModel::Point, ContactModel::Soft { torsion: 0.1 }] {
        let g = loaded_squeeze(&contacts, model, 0.4, load, 6.0).unwrap();
        // each finger presses 2 and lifts 0.3: margin 0.4 · 2 − 0.3
        assert!((g.margin - 0.5).abs() < 1e-7, "{model:?}: {}", g.margin);
        for f in &g.forces {
            assert!((dot(f.force, [0.0, 0.0, 1.0]) - 0.3).abs() < 1e-7, "{f:?}");
            assert!(f.torsion.abs() < 1e-7);
        }
        assert!(g.holds());
        // least squeeze: the margin vanishes where 0.4 S / 3 = 0.3
        let least = least_squeeze(&contacts, model, 0.4, load).unwrap().unwrap();
        assert!((least - 2.25).abs() < 1e-6, "{least}");
        // least friction at squeeze 6: μ · 2 = 0.3
        let mu = least_friction_loaded(&contacts, model, load, 6.0).unwrap();
        assert!((mu - 0.15).abs() < 1e-7, "{mu}");
    }
}

#[test]
fn without_a_load_it_is_the_unloaded_squeeze() {
    let mut rng = SampleRng::seeded(11);
    for _ in 0..10 {
        let c = grasp(&mut rng);
        let cert = squeeze(&c, ContactModel::Point, 0.8).unwrap();
        let g = loaded_squeeze(&c, ContactModel::Point, 0.8, Wrench::default(), 5.0).unwrap();
        assert!(
            (g.margin - 5.0 * cert.least_margin()).abs() < 1e-6,
            "{} vs {}",
            g.margin,
            5.0 * cert.least_margin()
        );
    }
}

#[test]
fn loaded_forces_balance_the_load_and_no_internal_force_improves_them() {
    let mut rng = SampleRng::seeded(7);
    let mu = 0.7;
    let s = 10.0;
    let mut compared = 0;
    for trial in 0..20 {
        let c = grasp(&mut rng);
        let load = Wrench {
            force: [0, 1, 2].map(|_| uniform(&mut rng, -1.5, 1.5)),
            moment: if trial % 2 == 0 {
                [0.0; 3]
            } else {
                [0, 1, 2].map(|_| uniform(&mut rng, -0.5, 0.5))
            },
        };
        let g = loaded_squeeze(&c, ContactModel::Point, mu, load, s).unwrap();
        // statics, recomputed: Σ f = −F, Σ p × f = −M, Σ f_n = S
        let mut sum = [0.0; 3];
        let mut moment = [0.0; 3];
        let mut normal = 0.0;
        for (ci, f) in c.iter().zip(&g.forces) {
            let m = cross(ci.p, f.force);
            (0..3).for_each(|r| {
                sum[r] += f.force[r];
                moment[r] += m[r];
            });
            normal += dot(f.force, ci.n);
            assert!((f.margin - margin(f.force, ci.n, mu)).abs() < 1e-9);
        }
        for r in 0..3 {
            assert!((sum[r] + load.force[r]).abs() < 1e-9 * s, "trial {trial}");
            assert!(
                (moment[r] + load.moment[r]).abs() < 1e-9 * s,
                "trial {trial}"
            );
        }
        assert!((normal - s).abs() < 1e-9 * s);
        // the squeeze-plus-pseudo-inverse distribution it replaces is never better
        let cert = squeeze(&c, ContactModel::Point, mu).unwrap();
        let shares = cert.shares(&c);
        let tips: Vec<[f64; 3]> = c.iter().map(|ci| ci.p).collect();
        let carry = least_norm_load(&tips, &shares, load.force);
        let torque_free = load.moment == [0.0; 3];
        if torque_free {
            let old = (0..4)
                .map(|i| {
                    let f = [0, 1, 2].map(|r| s * cert.forces[i].force[r] + carry[i][r]);
                    margin(f, c[i].n, mu)
                })
                .fold(f64::INFINITY, f64::min);
            assert!(
                g.margin >= old - 1e-7,
                "trial {trial}: {} < {old}",
                g.margin
            );
            compared += 1;
        }
        // no step along an internal force that keeps the squeeze raises the least margin
        for v in internal_directions(&c) {
            for eps in [1e-3, -1e-3] {
                let m = (0..4)
                    .map(|i| {
                        let f = [0, 1, 2].map(|r| g.forces[i].force[r] + eps * s * v[3 * i + r]);
                        margin(f, c[i].n, mu)
                    })
                    .fold(f64::INFINITY, f64::min);
                assert!(
                    m <= g.margin + 1e-9 * s,
                    "trial {trial}: {m} > {}",
                    g.margin
                );
            }
        }
    }
    assert_eq!(compared, 10);
}

#[test]
fn the_least_squeeze_is_where_the_margin_vanishes() {
    let mut rng = SampleRng::seeded(5);
    let mu = 0.6;
    let mut seen = 0;
    for _ in 0..10 {
        let c = grasp(&mut rng);
        let load = Wrench {
            force: [
                uniform(&mut rng, -1.0, 1.0),
                uniform(&mut rng, -1.0, 1.0),
                -2.0,
            ],
            moment: [0.0; 3],
        };
        let Some(least) = least_squeeze(&c, ContactModel::Point, mu, load).unwrap() else {
            continue;
        };
        seen += 1;
        let above = loaded_squeeze(&c, ContactModel::Point, mu, load, least * 1.01).unwrap();
        let below = loaded_squeeze(&c, ContactModel::Point, mu, load, least * 0.99).unwrap();
        assert!(above.margin > 0.0, "{least}: {}", above.margin);
        assert!(below.margin < 0.0, "{least}: {}", below.margin);
    }
    assert!(seen >= 8, "{seen}");
    // no load needs no squeeze
    let c = grasp(&mut rng);
    assert_eq!(
        least_squeeze(&c, ContactModel::Point, mu, Wrench::default()).unwrap(),
        Some(0.0)
    );
}

#[test]
fn a_bad_load_or_squeeze_is_named() {
    let mut rng = SampleRng::seeded(3);
    let c = grasp(&mut rng);
    let bad = Wrench {
        force: [f64::NAN, 0.0, 0.0],
        moment: [0.0; 3],
    };
    let e = loaded_squeeze(&c, ContactModel::Point, 0.5, bad, 1.0).unwrap_err();
    assert!(
        matches!(e, GraspError::Load(_)) && e.to_string().contains("not finite"),
        "{e}"
    );
    for s in [0.0, -1.0, f64::INFINITY] {
        let e = loaded_squeeze(&c, ContactModel::Point, 0.5, Wrench::default(), s).unwrap_err();
        assert!(e.to_string().contains("squeeze must be positive"), "{e}");
    }
    let e = least_squeeze(&c, ContactModel::Point, 0.5, bad).unwrap_err();
    assert!(e.to_string().contains("not finite"), "{e}");
}

/// A weight of 2 along −z tilted by up to 1 sideways, about the origin.
fn tilted_weight(rng: &mut SampleRng) -> Wrench {
    Wrench {
        force: [uniform(rng, -1.0, 1.0), uniform(rng, -1.0, 1.0), -2.0],
        moment: [0.0; 3],
    }
}

#[test]
fn the_least_friction_is_where_the_loaded_margin_vanishes() {
    let mut rng = SampleRng::seeded(9);
    for _ in 0..10 {
        let (c, load) = (grasp(&mut rng), tilted_weight(&mut rng));
        let mu = least_friction_loaded(&c, ContactModel::Point, load, 8.0).unwrap();
        assert!(mu.is_finite() && mu > 0.0, "{mu}");
        // the loaded margin is negative below it and nonnegative just above it
        let above = loaded_squeeze(&c, ContactModel::Point, mu * (1.0 + 1e-6), load, 8.0).unwrap();
        let below = loaded_squeeze(&c, ContactModel::Point, mu * 0.99, load, 8.0).unwrap();
        assert!(above.margin > -1e-9, "{mu}: {}", above.margin);
        assert!(below.margin < 0.0, "{mu}: {}", below.margin);
    }
}

#[test]
fn a_search_from_a_floor_or_a_guess_finds_the_same_least_friction() {
    // the planner's Ψ asks for max(closure's μ*, loaded μ*), searched from the previous
    // sample's: every floor and guess — near, far, above and below the root — gives the root of
    // the plain search to its relative 1e-9, or the floor where the floor carries the load
    let mut rng = SampleRng::seeded(21);
    for _ in 0..10 {
        let (c, load) = (grasp(&mut rng), tilted_weight(&mut rng));
        let mu = least_friction_loaded(&c, ContactModel::Point, load, 8.0).unwrap();
        for floor in [0.0, 0.3 * mu, 0.999 * mu, 1.5 * mu] {
            for guess in [
                None,
                Some(mu),
                Some(0.5 * mu),
                Some(1.000001 * mu),
                Some(40.0 * mu),
            ] {
                let search = FrictionSearch { floor, guess };
                let got = least_friction_loaded_above(&c, ContactModel::Point, load, 8.0, search)
                    .unwrap();
                let want = mu.max(floor);
                assert!(
                    (got - want).abs() <= 2e-9 * want,
                    "floor {floor} guess {guess:?}: {got} against {want}"
                );
            }
        }
    }
    let c = grasp(&mut rng);
    let search = FrictionSearch {
        floor: -1.0,
        guess: None,
    };
    let e = least_friction_loaded_above(&c, ContactModel::Point, Wrench::default(), 1.0, search)
        .unwrap_err();
    assert!(e.to_string().contains("floor must be at least 0"), "{e}");
}
