//! Accuracy presets: named points on the measured speed–accuracy trade (issue 10). A preset
//! fixes the resolution (points per unit length), the step and the orders; every other setting
//! keeps its default, and a scene's explicit keys override the preset's. A preset is never
//! hashed itself: the cache key sees only the [`Numerics`] it resolves to, so `standard` and
//! the defaults written out give the same key.
//!
//! The figures behind each choice are those of `experiments/convergence_orders.yaml` (see the
//! README's table): trajectory error against a fine reference over a short horizon, and cost
//! per turnover time.

/// A named accuracy preset.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Accuracy {
    /// Cheaper than `standard`: twice the step, fourth-order differences, and two tension
    /// corrections per step onto the length constraint, which hold the length in dense contact
    /// at that step (the step alone fails there). About 4× `standard`'s trajectory error:
    /// exploration and dynamics-only scenes.
    Draft,
    /// Today's defaults (64 points per unit length, dt = 2e-3, FD order 6, BDF2).
    Standard,
    /// Twice the resolution and half the step of `standard`, for checking a result.
    Fine,
}

/// What a preset sets.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PresetSettings {
    /// Grid points per unit length (N = this × λ, at least 64).
    pub points_per_length: f64,
    /// Requested time step (turnover times).
    pub dt: f64,
    /// Finite-difference order.
    pub fd_order: usize,
    /// BDF order.
    pub bdf_order: usize,
    /// Tension corrections per step onto the length constraint
    /// ([`super::Numerics::constraint_corrections`]).
    pub constraint_corrections: u32,
}

impl Accuracy {
    /// Every preset, coarsest first.
    pub const ALL: [Accuracy; 3] = [Accuracy::Draft, Accuracy::Standard, Accuracy::Fine];

    /// The manifest spelling.
    pub fn name(self) -> &'static str {
        match self {
            Accuracy::Draft => "draft",
            Accuracy::Standard => "standard",
            Accuracy::Fine => "fine",
        }
    }

    /// The preset spelled `name` (exact, lower case).
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|a| a.name() == name)
    }

    /// The settings the preset resolves to. `Standard` is exactly the defaults
    /// ([`super::Numerics::default`] and 64 points per unit length).
    pub fn settings(self) -> PresetSettings {
        let d = super::Numerics::default();
        match self {
            Accuracy::Draft => PresetSettings {
                points_per_length: DEFAULT_POINTS_PER_LENGTH,
                dt: 2.0 * d.dt,
                fd_order: 4,
                bdf_order: d.bdf_order,
                constraint_corrections: 2,
            },
            Accuracy::Standard => PresetSettings {
                points_per_length: DEFAULT_POINTS_PER_LENGTH,
                dt: d.dt,
                fd_order: d.fd_order,
                bdf_order: d.bdf_order,
                constraint_corrections: d.constraint_corrections,
            },
            Accuracy::Fine => PresetSettings {
                points_per_length: 2.0 * DEFAULT_POINTS_PER_LENGTH,
                dt: 0.5 * d.dt,
                fd_order: d.fd_order,
                bdf_order: d.bdf_order,
                constraint_corrections: d.constraint_corrections,
            },
        }
    }
}

/// Default grid resolution: points per unit length of fiber (N = 64 λ, at least 64 points).
/// With the default clustering 0.25 it is the least that the contact resolution rule (widest
/// spacing ≤ 2 r0) accepts at r0 = 1e-2, so no preset goes coarser.
pub const DEFAULT_POINTS_PER_LENGTH: f64 = 64.0;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn standard_is_the_defaults_and_names_round_trip() {
        let d = crate::fiber::Numerics::default();
        let s = Accuracy::Standard.settings();
        assert_eq!(
            (s.dt, s.fd_order, s.bdf_order, s.constraint_corrections),
            (d.dt, d.fd_order, d.bdf_order, d.constraint_corrections)
        );
        for a in Accuracy::ALL {
            assert_eq!(Accuracy::from_name(a.name()), Some(a));
        }
        assert_eq!(Accuracy::from_name("Fine"), None);
    }
}
