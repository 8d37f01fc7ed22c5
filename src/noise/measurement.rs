//! The measurement stage: misalignment, saturation and quantisation, the
//! three sensor errors that are not additive, applied to the full measured
//! rate of a block of samples.
//!
//! When a [`NoiseModel`] has none of them the simulation kernel keeps its
//! fast path (gain ⊙ ω + additive noise, folded into the half-angle
//! vector). When it has any, [`MeasurementStage::measure`] computes
//! the measured rate of each sample of a block, in the order of
//! [`super`]'s doc comment,
//!
//! ```text
//! ω̃ = Q( clip( (1+s) ⊙ (M·ω) + b_rb + a_k , ±FS ) )      a_k = b_bi,k + σ⊙n_k
//! ```
//!
//! and the kernel's `MEASURED` variant integrates ω̃·Δt/2 (the stage
//! [`scaled`](MeasurementStage::scaled) by Δt/2 acts on half-angle increments).
//! Q(x) = q·round(x/q) is a mid-tread quantiser of resolution q (rad/s per
//! LSB) and clip limits each axis to the full scale ±FS (rad/s).
//!
//! ```
//! use gyrodrift::noise::{MeasurementStage, NoiseModel};
//! let model = NoiseModel { full_scale: Some(1.0.into()), resolution: Some(0.25.into()), ..Default::default() };
//! let stage = MeasurementStage::of(&model).unwrap();
//! assert_eq!(stage.measure([0.3, -2.0, 0.6], [0.0; 3]), [0.25, -1.0, 0.5]);
//! assert!(MeasurementStage::of(&NoiseModel::default()).is_none());
//! ```

use super::NoiseModel;

/// The non-additive part of a noise model, ready to apply.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasurementStage {
    /// Misalignment matrix M (rows: sensor axes), identity when aligned.
    misalignment: Option<[[f64; 3]; 3]>,
    /// 1 + s per axis.
    gain: [f64; 3],
    /// Full scale per axis, rad/s.
    full_scale: Option<[f64; 3]>,
    /// Resolution per axis, rad/s per LSB.
    resolution: Option<[f64; 3]>,
}

impl MeasurementStage {
    /// The stage of `model`, or `None` when it has no misalignment,
    /// saturation or quantisation (the kernel's fast path).
    pub fn of(model: &NoiseModel) -> Option<MeasurementStage> {
        if model.misalignment.is_none() && model.full_scale.is_none() && model.resolution.is_none()
        {
            return None;
        }
        Some(MeasurementStage {
            misalignment: model.misalignment,
            gain: model
                .scale_factor
                .map_or([1.0; 3], |s| s.0.map(|s| 1.0 + s)),
            full_scale: model.full_scale.map(|f| f.0),
            resolution: model.resolution.map(|r| r.0),
        })
    }

    /// The measured rate (rad/s) for the true rate `omega` and the
    /// additive errors `additive` (residual bias + bias instability + white noise, rad/s).
    #[inline]
    pub fn measure(&self, omega: [f64; 3], additive: [f64; 3]) -> [f64; 3] {
        let w = self.measure_unclipped(omega);
        let mut out = [0, 1, 2].map(|i| w[i] + additive[i]);
        if let Some(fs) = &self.full_scale {
            for i in 0..3 {
                out[i] = out[i].clamp(-fs[i], fs[i]);
            }
        }
        if let Some(q) = &self.resolution {
            for i in 0..3 {
                out[i] = q[i] * (out[i] / q[i]).round();
            }
        }
        out
    }

    /// True when the true rate `omega` (rad/s), through misalignment and
    /// scale factor, lies beyond the full scale on some axis: with no
    /// additive error the measurement clips there. False without a full
    /// scale.
    ///
    /// # Example
    ///
    /// ```
    /// use gyrodrift::noise::{MeasurementStage, NoiseModel};
    /// let model = NoiseModel { full_scale: Some(1.0.into()), scale_factor: Some(0.1.into()), ..Default::default() };
    /// let stage = MeasurementStage::of(&model).unwrap();
    /// assert!(!stage.clips([0.9, 0.0, -0.9])); // 0.99 rad/s measured
    /// assert!(stage.clips([0.0, 0.95, 0.0])); // 1.045 rad/s measured
    /// ```
    pub fn clips(&self, omega: [f64; 3]) -> bool {
        let Some(fs) = &self.full_scale else {
            return false;
        };
        let w = self.measure_unclipped(omega);
        (0..3).any(|i| w[i].abs() > fs[i])
    }

    /// (1+s) ⊙ (M·ω): the measured rate before any additive error,
    /// saturation or quantisation.
    #[inline]
    fn measure_unclipped(&self, omega: [f64; 3]) -> [f64; 3] {
        let w = match &self.misalignment {
            Some(m) => {
                [0, 1, 2].map(|i| m[i][0] * omega[0] + m[i][1] * omega[1] + m[i][2] * omega[2])
            }
            None => omega,
        };
        [0, 1, 2].map(|i| self.gain[i] * w[i])
    }

    /// The same stage acting on rates multiplied by `k` > 0 (e.g. Δt/2, so
    /// that it maps true half-angle increments ω·Δt/2 and scaled additive
    /// noise to measured half-angle increments ω̃·Δt/2): full scale and
    /// resolution are multiplied by `k`; misalignment and scale factor are
    /// linear and stay. (Equal to scaling ω̃ except for rounding in the last
    /// bit, which can move a value lying exactly on a quantisation midpoint.)
    pub fn scaled(&self, k: f64) -> MeasurementStage {
        MeasurementStage {
            misalignment: self.misalignment,
            gain: self.gain,
            full_scale: self.full_scale.map(|f| f.map(|f| f * k)),
            resolution: self.resolution.map(|q| q.map(|q| q * k)),
        }
    }
}
