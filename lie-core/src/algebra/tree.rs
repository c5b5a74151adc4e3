//! Bracket trees: Lie monomials such as `[g1,[g1,g2]]`, parsed from and printed to the text
//! form of DESIGN.md §2 (no spaces; generators `g1 … gm`).
//!
//! ```
//! use lie_core::Tree;
//! let t: Tree = "[g1,[g1,g2]]".parse().unwrap();
//! assert_eq!(t.degree(), 3);
//! assert_eq!(t.to_string(), "[g1,[g1,g2]]");
//! assert_eq!(t.to_latex(), "[X_{1},[X_{1},X_{2}]]");
//! ```

use crate::word::{Letter, Word};
use crate::LieError;
use std::fmt;
use std::str::FromStr;

/// A bracket tree over generators (letters `0 … m-1`).
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Tree {
    /// Generator `g(k+1)`.
    Gen(Letter),
    /// `[left, right]`.
    Br(Box<Tree>, Box<Tree>),
}

impl Tree {
    /// `[a, b]`.
    pub fn br(a: Tree, b: Tree) -> Tree {
        Tree::Br(Box::new(a), Box::new(b))
    }

    /// Number of generator leaves.
    pub fn degree(&self) -> usize {
        match self {
            Tree::Gen(_) => 1,
            Tree::Br(a, b) => a.degree() + b.degree(),
        }
    }

    /// Largest letter used plus one (the least number of generators that can hold it).
    pub fn generators_needed(&self) -> usize {
        match self {
            Tree::Gen(l) => *l as usize + 1,
            Tree::Br(a, b) => a.generators_needed().max(b.generators_needed()),
        }
    }

    /// Leaves left to right.
    pub fn foliage(&self) -> Word {
        let mut w = Word::new();
        self.push_foliage(&mut w);
        w
    }

    fn push_foliage(&self, w: &mut Word) {
        match self {
            Tree::Gen(l) => w.push(*l),
            Tree::Br(a, b) => {
                a.push_foliage(w);
                b.push_foliage(w);
            }
        }
    }

    /// LaTeX with `X_{k}` generators.
    pub fn to_latex(&self) -> String {
        match self {
            Tree::Gen(l) => format!("X_{{{}}}", l + 1),
            Tree::Br(a, b) => format!("[{},{}]", a.to_latex(), b.to_latex()),
        }
    }
}

impl fmt::Display for Tree {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Tree::Gen(l) => write!(f, "g{}", l + 1),
            Tree::Br(a, b) => write!(f, "[{a},{b}]"),
        }
    }
}

impl FromStr for Tree {
    type Err = LieError;
    fn from_str(s: &str) -> Result<Self, LieError> {
        let bytes: Vec<u8> = s.bytes().filter(|c| !c.is_ascii_whitespace()).collect();
        let mut pos = 0;
        let t = parse(&bytes, &mut pos, s)?;
        if pos != bytes.len() {
            return Err(parse_err(s, pos, "unexpected trailing text"));
        }
        Ok(t)
    }
}

fn parse_err(s: &str, pos: usize, what: &str) -> LieError {
    LieError::Parse(format!("{what} at column {} in {s:?}", pos + 1))
}

fn parse(b: &[u8], pos: &mut usize, src: &str) -> Result<Tree, LieError> {
    match b.get(*pos) {
        Some(b'[') => {
            *pos += 1;
            let left = parse(b, pos, src)?;
            if b.get(*pos) != Some(&b',') {
                return Err(parse_err(src, *pos, "expected ','"));
            }
            *pos += 1;
            let right = parse(b, pos, src)?;
            if b.get(*pos) != Some(&b']') {
                return Err(parse_err(src, *pos, "expected ']'"));
            }
            *pos += 1;
            Ok(Tree::br(left, right))
        }
        Some(b'g') => {
            *pos += 1;
            let start = *pos;
            while b.get(*pos).is_some_and(|c| c.is_ascii_digit()) {
                *pos += 1;
            }
            let digits = std::str::from_utf8(&b[start..*pos]).unwrap_or("");
            match digits.parse::<usize>() {
                Ok(k) if (1..=256).contains(&k) => Ok(Tree::Gen((k - 1) as Letter)),
                _ => Err(parse_err(
                    src,
                    start,
                    "expected a generator number 1..=256 after 'g'",
                )),
            }
        }
        _ => Err(parse_err(src, *pos, "expected a generator gK or '['")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_errors() {
        for s in ["g1", "[g1,g2]", "[[g1,g2],[g1,[g1,g3]]]"] {
            assert_eq!(s.parse::<Tree>().unwrap().to_string(), s);
        }
        for bad in ["", "[g1]", "[g1,g2", "g0", "x", "[g1,g2]]"] {
            assert!(bad.parse::<Tree>().is_err(), "{bad}");
        }
        let t: Tree = "[g3,[g1,g2]]".parse().unwrap();
        assert_eq!(t.foliage(), vec![2, 0, 1]);
        assert_eq!(t.generators_needed(), 3);
    }
}
