//! Records the commit the runner is built from, and whether the code differed from it, so that
//! every realization's record says which code computed it (issue 9: provenance from the
//! results, not from the moment a report is rendered). Without git (a source tarball) both are
//! `unknown`.

use std::path::{Path, PathBuf};
use std::process::Command;

fn git(root: &Path, args: &[&str]) -> Option<String> {
    let out = Command::new("git")
        .arg("-C")
        .arg(root)
        .args(args)
        .output()
        .ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

fn main() {
    let manifest = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").unwrap_or_default());
    let root = manifest.parent().unwrap_or(&manifest).to_path_buf();
    // The code that computes: both crates and the lock file. Reports, manifests and committed
    // results do not make a build dirty.
    let code = ["engine", "runner", "Cargo.toml", "Cargo.lock"];
    for p in code {
        println!("cargo:rerun-if-changed={}", root.join(p).display());
    }
    let commit = git(&root, &["rev-parse", "HEAD"]);
    let dirty = commit.as_ref().and_then(|_| {
        let mut args = vec!["status", "--porcelain", "--"];
        args.extend(code);
        git(&root, &args).map(|s| !s.is_empty())
    });
    // A new commit moves HEAD or the branch it points to: rebuild to record it.
    if commit.is_some() {
        let mut watched = vec!["HEAD".to_string(), "packed-refs".to_string()];
        if let Some(branch) = git(&root, &["symbolic-ref", "-q", "HEAD"]) {
            watched.push(branch);
        }
        for w in watched {
            if let Some(p) = git(&root, &["rev-parse", "--git-path", &w]) {
                let p = root.join(p);
                if p.exists() {
                    println!("cargo:rerun-if-changed={}", p.display());
                }
            }
        }
    }
    println!(
        "cargo:rustc-env=KNOTFLOW_COMMIT={}",
        commit.unwrap_or_else(|| "unknown".into())
    );
    println!(
        "cargo:rustc-env=KNOTFLOW_TREE={}",
        match dirty {
            Some(true) => "dirty",
            Some(false) => "clean",
            None => "unknown",
        }
    );
}
