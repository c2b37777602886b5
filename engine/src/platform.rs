//! The CPU features a build assumes against those of the machine it runs on.
//!
//! The workspace builds for x86-64-v3 (`.cargo/config.toml`). Started on a CPU without those
//! features the program would die on an illegal instruction at its first vector loop; the
//! binaries call [`missing_cpu_features`] first and exit with a message instead.

/// The features this build was compiled to use that the running CPU lacks (empty where it has
/// them all, and on other architectures).
pub fn missing_cpu_features() -> Vec<&'static str> {
    #[allow(unused_mut)]
    let mut missing = Vec::new();
    #[cfg(target_arch = "x86_64")]
    {
        macro_rules! check {
            ($($feature:tt),*) => {
                $(
                    if cfg!(target_feature = $feature) && !std::is_x86_feature_detected!($feature) {
                        missing.push($feature);
                    }
                )*
            };
        }
        check!("avx", "avx2", "fma", "bmi1", "bmi2", "lzcnt", "movbe", "f16c");
    }
    missing
}

/// An error message naming the missing features and the rebuild that avoids them, or `None`
/// where the CPU runs this build.
pub fn unsupported_cpu_message() -> Option<String> {
    let missing = missing_cpu_features();
    (!missing.is_empty()).then(|| {
        format!(
            "this build uses CPU features that this machine lacks ({}); rebuild for it with \
             RUSTFLAGS=\"-C target-cpu=native\" cargo build --release",
            missing.join(", ")
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The build machine runs its own tests, so it must have what the build assumes; on a
    /// build for baseline x86-64 the list is empty by construction.
    #[test]
    fn the_test_machine_has_every_feature_the_build_uses() {
        assert_eq!(missing_cpu_features(), Vec::<&str>::new());
        assert_eq!(unsupported_cpu_message(), None);
    }
}
