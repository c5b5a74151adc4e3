use super::*;
use crate::collision::Geometry;

const EYE: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

fn shape(xyz: [f64; 3], geometry: Geometry) -> Shape {
    Shape {
        rotation: EYE,
        xyz,
        geometry,
    }
}

/// The vertices of a fingertip mesh: a cylinder of radius `r` along −y from the origin to
/// `y = −l`, closed by a hemisphere, offset by `z0` from the joint axis (as the LEAP hand's
/// fingertip sits beside its joint).
fn fingertip_mesh(r: f64, l: f64, z0: f64) -> Vec<[f64; 3]> {
    let mut p = Vec::new();
    for i in 0..48 {
        let a = std::f64::consts::TAU * i as f64 / 48.0;
        for j in 0..=10 {
            p.push([r * a.cos(), -l * j as f64 / 10.0, z0 + r * a.sin()]);
        }
        for j in 1..=12 {
            let b = std::f64::consts::FRAC_PI_2 * j as f64 / 12.0;
            let s = r * b.cos();
            p.push([s * a.cos(), -l - r * b.sin(), z0 + s * a.sin()]);
        }
    }
    p
}

#[test]
fn a_sphere_is_its_own_fit() {
    let s = shape([0.003, -0.04, 0.0145], Geometry::Sphere { radius: 0.012 });
    let fit = fit_tip_sphere(&[s]).unwrap();
    assert!((fit.radius - 0.012).abs() < 1e-12, "{fit:?}");
    for (c, e) in fit.centre.iter().zip([0.003, -0.04, 0.0145]) {
        assert!((c - e).abs() < 1e-12, "{fit:?}");
    }
    assert!(fit.deviation < 1e-12, "{fit:?}");
}

#[test]
fn a_mesh_fingertip_gets_the_sphere_of_its_rounded_end() {
    let mesh = fingertip_mesh(0.011, 0.03, 0.0145);
    let fit = fit_tip_sphere(&[shape([0.0; 3], Geometry::Hull { points: mesh })]).unwrap();
    // the hemisphere's centre and radius, to the mesh's faceting (48 and 12 divisions)
    assert!((fit.radius - 0.011).abs() < 2e-4, "{fit:?}");
    let want = [0.0, -0.03, 0.0145];
    for (c, e) in fit.centre.iter().zip(want) {
        assert!((c - e).abs() < 3e-4, "{fit:?}");
    }
    assert!(fit.deviation < 3e-4, "{fit:?}");
}

#[test]
fn a_rotated_and_moved_tip_is_fitted_in_the_links_frame() {
    // the same mesh in a shape frame turned 90° about x (its −y axis along the link's −z) and
    // moved: the fit is in the link's frame
    let mesh = fingertip_mesh(0.01, 0.02, 0.0);
    let rx = [[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]];
    let s = Shape {
        rotation: rx,
        xyz: [0.01, 0.0, 0.0],
        geometry: Geometry::Hull { points: mesh },
    };
    let fit = fit_tip_sphere(&[s]).unwrap();
    // the end's centre (0, −0.02, 0) maps to (0.01, 0, −0.02)
    let want = [0.01, 0.0, -0.02];
    for (c, e) in fit.centre.iter().zip(want) {
        assert!((c - e).abs() < 3e-4, "{fit:?}");
    }
    assert!((fit.radius - 0.01).abs() < 2e-4, "{fit:?}");
}

#[test]
fn a_capsule_and_a_cylinder_end() {
    let capsule = shape(
        [0.0, 0.0, 0.02],
        Geometry::Capsule {
            radius: 0.008,
            length: 0.04,
        },
    );
    let fit = fit_tip_sphere(&[capsule]).unwrap();
    assert!((fit.radius - 0.008).abs() < 1e-9 && (fit.centre[2] - 0.04).abs() < 1e-9);
    // a box's flat end is not a sphere
    let flat = shape(
        [0.0, 0.0, 0.02],
        Geometry::Box {
            size: [0.03, 0.03, 0.04],
        },
    );
    let err = fit_tip_sphere(&[flat]).unwrap_err();
    assert!(err.contains("not like a sphere"), "{err}");
}

#[test]
fn no_shapes_no_sphere() {
    let err = fit_tip_sphere(&[]).unwrap_err();
    assert!(err.contains("no collision shapes"), "{err}");
}

#[test]
fn the_support_function_of_each_shape() {
    let n = [0.6, 0.0, 0.8];
    let b = shape(
        [0.0; 3],
        Geometry::Box {
            size: [2.0, 4.0, 6.0],
        },
    );
    assert!((b.support(n) - (0.6 + 2.4)).abs() < 1e-12);
    let c = shape(
        [0.0; 3],
        Geometry::Cylinder {
            radius: 1.0,
            length: 2.0,
        },
    );
    assert!((c.support(n) - (0.6 + 0.8)).abs() < 1e-12);
    let h = shape(
        [1.0, 0.0, 0.0],
        Geometry::Hull {
            points: vec![[0.0, 0.0, 1.0], [1.0, 0.0, 0.0]],
        },
    );
    assert!((h.support(n) - (0.6 + 0.8)).abs() < 1e-12);
}
