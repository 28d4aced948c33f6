//! Actuator-torque uncertainty (the listing's ParamUncertainty, Q-C4).

use crate::MsRand;

/// How the random factor `r` of `u₁ = (1 + r) u` is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum NoiseMode {
    /// The listing: `r = 2·noise·(0.5 − rand()/32767)` with C integer
    /// division, so `r = +noise` except when `rand() == 32767`.
    #[default]
    Code,
    /// `r = 2·noise·(0.5 − rand()/32767.0)`, uniform in `[−noise, noise]`.
    Uniform,
    /// `r = noise`: a constant actuator gain error (no draws).
    Gain,
}

/// Multiplies commanded motor torques by `1 + r`, one draw per joint in
/// index order per call, and only when `noise ≠ 0`.
#[derive(Debug, Clone, PartialEq)]
pub struct ActuatorUncertainty {
    /// Relative size of the error (0.6 for the thesis' "60 %").
    pub noise: f64,
    /// The draw.
    pub mode: NoiseMode,
    rand: MsRand,
}

impl ActuatorUncertainty {
    /// An uncertainty with the generator seeded by `seed`.
    pub fn new(noise: f64, mode: NoiseMode, seed: u32) -> ActuatorUncertainty {
        ActuatorUncertainty {
            noise,
            mode,
            rand: MsRand::new(seed),
        }
    }

    /// Writes the applied torques `(1 + r_i) u_i` into `out`.
    ///
    /// # Panics
    /// If the slices differ in length.
    pub fn apply(&mut self, u: &[f64], out: &mut [f64]) {
        assert_eq!(u.len(), out.len(), "length mismatch");
        if self.noise == 0.0 {
            out.copy_from_slice(u);
            return;
        }
        for (o, &v) in out.iter_mut().zip(u) {
            let r = match self.mode {
                NoiseMode::Code => {
                    let draw = self.rand.next_value();
                    2.0 * self.noise * (0.5 - f64::from(draw / MsRand::MAX))
                }
                NoiseMode::Uniform => {
                    let draw = self.rand.next_value();
                    2.0 * self.noise * (0.5 - f64::from(draw) / f64::from(MsRand::MAX))
                }
                NoiseMode::Gain => self.noise,
            };
            *o = (1.0 + r) * v;
        }
    }
}
