//! `cargo xtask` as a user meets it: `--help` prints the usage and succeeds; bad usage
//! exits 2 with the usage on stderr; neither panics.

use std::process::Command;

fn xtask(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args(args)
        .env("RUST_BACKTRACE", "1")
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn help_prints_the_usage_and_succeeds() {
    for args in [&["--help"][..], &["-h"], &["help"], &["generate", "--help"]] {
        let (code, stdout, stderr) = xtask(args);
        assert_eq!(code, 0, "{args:?}: {stderr}");
        assert!(
            stdout.starts_with("usage: cargo xtask"),
            "{args:?}: {stdout}"
        );
        assert!(stdout.contains("generate --check"), "{stdout}");
        assert!(stderr.is_empty(), "{args:?}: {stderr}");
    }
}

#[test]
fn bad_usage_exits_2_with_the_usage() {
    for (args, says) in [
        (&[][..], "no command given"),
        (&["bogus"], "unknown arguments `bogus`"),
        (
            &["generate", "--chek"],
            "unknown arguments `generate --chek`",
        ),
    ] {
        let (code, stdout, stderr) = xtask(args);
        assert_eq!(code, 2, "{args:?}: {stderr}");
        assert!(stdout.is_empty(), "{args:?}: {stdout}");
        assert!(stderr.starts_with(&format!("error: {says}")), "{stderr}");
        assert!(stderr.contains("usage: cargo xtask"), "{stderr}");
        assert!(
            !stderr.contains("backtrace") && !stderr.contains("panicked"),
            "{stderr}"
        );
    }
}
