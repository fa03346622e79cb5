//! Inert material: unreacted explosive before the detonation front reaches it
//! (docs/eos.md: "inert, p = 0, at rest").

use crate::physics::eos::EquationOfState;

/// Inert material, p = 0 and c^2 = 0: unreacted explosive (docs/eos.md).
///
/// An empty braced struct (not a unit struct) so that it goes through serde's
/// internally tagged enum like the other models and still rejects unknown keys.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Inert {}

impl EquationOfState for Inert {
    /// Not a gas: unreacted explosive, a solid.
    #[inline]
    fn is_gas(&self) -> bool {
        false
    }

    /// Inert by design: p = 0 and c = 0 (docs/eos.md).
    #[inline]
    fn is_inert(&self) -> bool {
        true
    }

    /// p = 0 (docs/eos.md).
    #[inline]
    fn pressure(&self, _rho: f64, _e: f64) -> f64 {
        0.0
    }

    /// c^2 = 0 (docs/eos.md).
    #[inline]
    fn sound_speed_sq(&self, _rho: f64, _e: f64) -> f64 {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::eos::test_util::fd_sound_speed_sq;

    #[test]
    fn zero_pressure_and_sound_speed() {
        let m = Inert {};
        for (rho, e) in [(1630.0, 0.0), (1630.0, 4.29e6), (2000.0, 1e7)] {
            assert_eq!(m.pressure(rho, e), 0.0);
            assert_eq!(m.sound_speed_sq(rho, e), 0.0);
            assert_eq!(fd_sound_speed_sq(&m, rho, e), 0.0);
        }
    }
}
