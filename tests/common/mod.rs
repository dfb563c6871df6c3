//! What the command-line tests share.

use std::process::Command;

/// Runs the `xnav` binary with `args`: its exit status, stdout and stderr.
pub fn xnav(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_xnav"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}
