//! The one `(u, v)` grid over an object's chart: `u` over the spec's `u_range`, `v` over
//! `[−π, π)` (the chart is periodic in `v`). Every sample of the surface — its size and
//! outward side, the ray starts of the nominal contacts, the clearance grid, the MJCF mesh —
//! is taken on it.

use std::f64::consts::PI;

/// Where along `u` the grid's rows lie.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rows {
    /// At the centres of `nu` equal cells (`(a + ½)/nu`): never on the chart's ends, where a
    /// surface of revolution may be singular.
    Centres,
    /// On `nu` points from end to end (`a/(nu − 1)`): a mesh closed at the poles.
    Ends,
}

/// The grid's points `(u, v)`, row by row (`u` outer, `v` inner), `nv` columns per row at
/// `v = −π + 2π b/nv`.
pub fn uv_grid(
    u_range: [f64; 2],
    nu: usize,
    nv: usize,
    rows: Rows,
) -> impl Iterator<Item = (f64, f64)> {
    let [u0, u1] = u_range;
    (0..nu).flat_map(move |a| {
        let u = match rows {
            Rows::Centres => u0 + (u1 - u0) * (a as f64 + 0.5) / nu as f64,
            Rows::Ends => u0 + (u1 - u0) * a as f64 / (nu - 1) as f64,
        };
        (0..nv).map(move |b| (u, -PI + 2.0 * PI * b as f64 / nv as f64))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_grid_covers_the_chart_row_by_row() {
        let g: Vec<_> = uv_grid([0.0, 1.0], 2, 4, Rows::Centres).collect();
        assert_eq!(g.len(), 8);
        assert_eq!(g[0], (0.25, -PI));
        assert_eq!(g[5], (0.75, -PI + 2.0 * PI / 4.0));
        let e: Vec<_> = uv_grid([0.0, 1.0], 3, 2, Rows::Ends).collect();
        assert_eq!((e[0].0, e[2].0, e[4].0), (0.0, 0.5, 1.0));
        assert!(e.iter().all(|p| p.1 < PI));
    }
}
