//! A link's mass and inertia, as a URDF's `<inertial>` gives them: what the MuJoCo export
//! gives the finger's bodies, so the servos carry the links' real weight and inertia.

/// `<inertial>`: the mass, the centre of mass and the inertia frame (`<origin xyz rpy>`, in
/// the link's frame), and the inertia tensor about the centre of mass in that frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertial {
    /// `<mass value>` (positive).
    pub mass: f64,
    /// `<origin xyz>`: the centre of mass.
    pub xyz: [f64; 3],
    /// `<origin rpy>`: the inertia frame.
    pub rpy: [f64; 3],
    /// `<inertia ixx ixy ixz iyy iyz izz>` (finite; a missing entry is 0).
    pub inertia: [f64; 6],
}

/// A link's inertial on a chain: the child link of joint `joint` (0-based in the chain's
/// joints), named `link`.
#[derive(Clone, Debug, PartialEq)]
pub struct LinkInertial {
    /// The joint whose child link it is.
    pub joint: usize,
    /// The link's name.
    pub link: String,
    /// Its mass and inertia.
    pub inertial: Inertial,
}

impl Inertial {
    /// Whether the tensor is one of a real body: positive definite (Sylvester's criterion)
    /// and its principal moments obey the triangle inequality `a + b ≥ c` (to 1e-9 of the
    /// largest), which every mass distribution does.
    pub fn is_physical(&self) -> bool {
        let [xx, xy, xz, yy, yz, zz] = self.inertia;
        let m = nalgebra::Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz);
        let e = m.symmetric_eigenvalues();
        let (lo, hi) = (e.min(), e.max());
        let sum = e.sum();
        lo > 0.0 && sum - 2.0 * hi >= -1e-9 * hi
    }
}
