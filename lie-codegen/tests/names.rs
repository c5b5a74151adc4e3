//! Every name a spec accepts generates valid Rust (issue 23): a system or hand named after any
//! Rust keyword — strict, reserved or weak — or with characters outside ASCII generates a
//! module that parses (the generator parses its own output and fails on a generator bug).

use std::path::{Path, PathBuf};

const KEYWORDS: &[&str] = &[
    "as",
    "break",
    "const",
    "continue",
    "crate",
    "else",
    "enum",
    "extern",
    "false",
    "fn",
    "for",
    "if",
    "impl",
    "in",
    "let",
    "loop",
    "match",
    "mod",
    "move",
    "mut",
    "pub",
    "ref",
    "return",
    "self",
    "Self",
    "static",
    "struct",
    "super",
    "trait",
    "true",
    "type",
    "unsafe",
    "use",
    "where",
    "while",
    "async",
    "await",
    "dyn",
    "abstract",
    "become",
    "box",
    "do",
    "final",
    "macro",
    "override",
    "priv",
    "typeof",
    "unsized",
    "virtual",
    "yield",
    "try",
    "gen",
    "union",
    "macro_rules",
    "raw",
    "safe",
    "_",
    "r#self",
    "名前",
    "ünïcode",
    "2fast",
];

fn scratch(test: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("strata-names-{}-{test}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn generate_named(dir: &Path, template: &str, name: &str) {
    let text = template.replacen(
        template.lines().find(|l| l.starts_with("name = ")).unwrap(),
        &format!("name = {name:?}"),
        1,
    );
    let path = dir.join("spec.toml");
    std::fs::write(&path, text).unwrap();
    let g = lie_codegen::generate_spec(&path, None)
        .unwrap_or_else(|e| panic!("a spec named {name:?}: {e}"));
    syn::parse_file(&g.source).unwrap_or_else(|e| panic!("{name:?}: {e}"));
    assert!(g.source.contains(&lie_codegen::type_name(name)));
}

#[test]
fn a_system_named_after_any_keyword_generates_valid_rust() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let template = std::fs::read_to_string(root.join("../examples/specs/unicycle.toml")).unwrap();
    let dir = scratch("system");
    for name in KEYWORDS {
        generate_named(&dir, &template, name);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_hand_named_self_generates_valid_rust() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let template = std::fs::read_to_string(root.join("../examples/specs/egg_hand.toml")).unwrap();
    let dir = scratch("hand");
    for name in ["self", "Self", "fn", "名前"] {
        generate_named(&dir, &template, name);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
