//! URDF documents tests and benches share.

/// A URDF chain `l0 → l1 → … → l{n}` of `n` revolute joints `q1 … q{n}` with general axes,
/// origins and rotations (every joint's numbers differ), limits ±1.
pub fn long_chain(n: usize) -> String {
    let mut s = String::from("<robot name=\"snake\">\n<link name=\"l0\"/>\n");
    for j in 1..=n {
        let a = j as f64;
        s += &format!(
            "<link name=\"l{j}\"/>\n<joint name=\"q{j}\" type=\"revolute\"><parent link=\"l{}\"/><child link=\"l{j}\"/>\
             <origin xyz=\"0.01 {:.4} 0.05\" rpy=\"{:.4} {:.4} {:.4}\"/><axis xyz=\"{:.3} {:.3} 1\"/>\
             <limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\n",
            j - 1,
            0.002 * a,
            0.1 * a.sin(),
            0.2 * a.cos(),
            0.05 * a,
            0.3 * (2.0 * a).sin(),
            0.2 * a.cos()
        );
    }
    s + "</robot>\n"
}
