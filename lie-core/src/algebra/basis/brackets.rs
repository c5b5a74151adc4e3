//! Bracket strings, `[g1,[g1,g2]]` (or in LaTeX `[X_{1},[X_{1},X_{2}]]`), appended to a byte
//! buffer without recursion or allocation per element; [`Brackets`] copies the elements of
//! low degree from a table written once, for long series.

use super::{Basis, Elem};
use crate::rational::push_int;

/// How many elements (those of the lowest degrees) [`Brackets`] writes once and copies.
const SHORT: usize = 4096;

impl Basis {
    /// Append the element's bracket, `[g1,[g1,g2]]` (or in LaTeX `[X_{1},[X_{1},X_{2}]]`), to
    /// `out` without recursion; `stack` is scratch space kept between calls, so writing a
    /// long series allocates nothing per term.
    ///
    /// ```
    /// use lie_core::{Basis, BasisKind};
    /// let b = Basis::new(BasisKind::Lyndon, 2, 3).unwrap();
    /// let (mut out, mut stack) = (Vec::new(), Vec::new());
    /// b.write_bracket(3, false, &mut out, &mut stack);
    /// assert_eq!(String::from_utf8(out).unwrap(), b.tree(3).to_string());
    /// ```
    pub fn write_bracket(
        &self,
        e: Elem,
        latex: bool,
        out: &mut Vec<u8>,
        stack: &mut Vec<(Elem, u8)>,
    ) {
        write(self, e, latex, None, out, stack);
    }
}

/// The brackets of a basis, with its lowest-degree elements (up to 4 096 of them, whole
/// degrees) written once and copied from then on: writing a degree-20 term then visits a few
/// nodes instead of forty scattered ones.
///
/// ```
/// use lie_core::{basis::Brackets, Basis, BasisKind};
/// let b = Basis::new(BasisKind::Lyndon, 2, 16).unwrap();
/// let brackets = Brackets::new(&b, false);
/// let (mut fast, mut plain, mut stack) = (Vec::new(), Vec::new(), Vec::new());
/// for e in b.iter() {
///     brackets.write(e, &mut fast, &mut stack);
///     b.write_bracket(e, false, &mut plain, &mut stack);
/// }
/// assert_eq!(fast, plain);
/// ```
pub struct Brackets<'a> {
    basis: &'a Basis,
    latex: bool,
    /// element `e < at.len() - 1` is `text[at[e]..at[e + 1]]`
    text: Vec<u8>,
    at: Vec<usize>,
}

impl<'a> Brackets<'a> {
    /// The table for `basis` (LaTeX names `X_{i}` when `latex`).
    pub fn new(basis: &'a Basis, latex: bool) -> Self {
        let short = (1..=basis.degree())
            .map(|d| basis.degree_start[d + 1])
            .take_while(|&n| n <= SHORT)
            .last()
            .unwrap_or(0);
        let (mut text, mut at, mut stack) = (Vec::new(), vec![0], Vec::new());
        for e in 0..short {
            write(basis, e, latex, None, &mut text, &mut stack);
            at.push(text.len());
        }
        Brackets {
            basis,
            latex,
            text,
            at,
        }
    }

    /// Append element `e`'s bracket to `out` (as [`Basis::write_bracket`] does).
    pub fn write(&self, e: Elem, out: &mut Vec<u8>, stack: &mut Vec<(Elem, u8)>) {
        write(
            self.basis,
            e,
            self.latex,
            Some((&self.text, &self.at)),
            out,
            stack,
        );
    }
}

/// The one traversal: brackets open, comma, close around the children; letters by name; an
/// element in `table` copied whole.
fn write(
    basis: &Basis,
    e: Elem,
    latex: bool,
    table: Option<(&[u8], &[usize])>,
    out: &mut Vec<u8>,
    stack: &mut Vec<(Elem, u8)>,
) {
    stack.clear();
    stack.push((e, 0));
    while let Some((e, state)) = stack.pop() {
        if let Some((text, at)) = table {
            if e + 1 < at.len() {
                out.extend_from_slice(&text[at[e]..at[e + 1]]);
                continue;
            }
        }
        let p = basis.nodes[e];
        if p.letter != 0 {
            let n = i128::from(p.letter);
            if latex {
                out.extend_from_slice(b"X_{");
                push_int(out, n);
                out.push(b'}');
            } else {
                out.push(b'g');
                push_int(out, n);
            }
            continue;
        }
        match state {
            0 => {
                out.push(b'[');
                stack.push((e, 1));
                stack.push((p.left as Elem, 0));
            }
            1 => {
                out.push(b',');
                stack.push((e, 2));
                stack.push((p.right as Elem, 0));
            }
            _ => out.push(b']'),
        }
    }
}
