//! Rust identifiers from names: the one mangling rule of the project.
//!
//! [`snake`] makes a snake_case identifier of any name: ASCII letters lowercased, ASCII
//! digits and `_` kept, a Greek letter spelled out (`θ0` → `theta0`), anything else `_`;
//! runs of `_` after the first letter or digit collapsed (`a--b` → `a_b`); the prefix `v`
//! when no ASCII letter or digit is left or the name starts with a digit (`1st` → `v1st`);
//! the prefix `v_` for a Rust keyword (`type` → `v_type`). awr-sym's straight-line programs
//! label their temporaries with it, awr-codegen names every generated identifier with it
//! (then makes it unique), awr-build names the modules of description files with it.

const KEYWORDS: &[&str] = &[
    "as", "async", "await", "break", "const", "continue", "crate", "dyn", "else", "enum", "extern",
    "false", "fn", "for", "gen", "if", "impl", "in", "let", "loop", "match", "mod", "move", "mut",
    "pub", "ref", "return", "self", "static", "struct", "super", "trait", "true", "type", "unsafe",
    "use", "where", "while", "abstract", "become", "box", "do", "final", "macro", "override",
    "priv", "try", "typeof", "unsized", "virtual", "yield", "union", "raw", "safe",
];

const GREEK: &[(char, &str)] = &[
    ('α', "alpha"),
    ('β', "beta"),
    ('γ', "gamma"),
    ('δ', "delta"),
    ('ε', "epsilon"),
    ('ζ', "zeta"),
    ('η', "eta"),
    ('θ', "theta"),
    ('ι', "iota"),
    ('κ', "kappa"),
    ('λ', "lambda"),
    ('μ', "mu"),
    ('ν', "nu"),
    ('ξ', "xi"),
    ('π', "pi"),
    ('ρ', "rho"),
    ('σ', "sigma"),
    ('τ', "tau"),
    ('υ', "upsilon"),
    ('φ', "phi"),
    ('χ', "chi"),
    ('ψ', "psi"),
    ('ω', "omega"),
];

/// Whether `s` is a Rust keyword (any edition, strict, reserved or weak).
pub fn is_keyword(s: &str) -> bool {
    KEYWORDS.contains(&s) || s == "_"
}

/// A snake_case identifier for a name (rules in the module doc; not yet unique).
pub fn snake(name: &str) -> String {
    let mut out = String::new();
    for c in name.chars() {
        if c.is_ascii_alphanumeric() || c == '_' {
            out.push(c.to_ascii_lowercase());
        } else if let Some((_, g)) = GREEK
            .iter()
            .find(|(g, _)| *g == c || g.to_uppercase().next() == Some(c))
        {
            out.push_str(g);
        } else {
            out.push('_');
        }
    }
    // Runs of `_` after the first letter or digit become one (`a--b` → `a_b`): rustc's
    // `non_snake_case` lint rejects `__` inside a name.
    let lead = out.len() - out.trim_start_matches('_').len();
    let mut collapsed = out[..lead].to_string();
    for c in out[lead..].chars() {
        if !(c == '_' && collapsed.ends_with('_') && collapsed.len() > lead) {
            collapsed.push(c);
        }
    }
    let mut out = collapsed;
    if !out.chars().any(|c| c.is_ascii_alphanumeric())
        || out.starts_with(|c: char| c.is_ascii_digit())
    {
        out.insert(0, 'v');
    }
    if is_keyword(&out) {
        out.insert_str(0, "v_");
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mangling_table() {
        for (name, want) in [
            ("hip_1", "hip_1"),
            ("L0", "l0"),
            ("type", "v_type"),
            ("self", "v_self"),
            ("Self", "v_self"),
            ("1st", "v1st"),
            ("front-left.wheel", "front_left_wheel"),
            ("a--b", "a_b"),
            ("a_", "a_"),
            ("θ0", "theta0"),
            ("Θ", "theta"),
            ("é", "v_"),
            ("_", "v_"),
            ("", "v"),
            ("ü_x", "__x"),
        ] {
            assert_eq!(snake(name), want, "{name}");
        }
    }
}
