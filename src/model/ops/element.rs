//! The element functions the kernels apply, one trait over f32 and f64: in f32 the vectorising
//! versions of [`super::fastmath`], in f64 libm's.

use super::Activation;

/// An element type with the activations (see [`Activation`]).
pub(crate) trait Act: Copy + Send + Sync + 'static {
    fn apply(self, act: Activation) -> Self;
    /// The slice as f32 (`None` in f64): the reduced-precision kernels read and write f32.
    fn as_f32(s: &[Self]) -> Option<&[f32]>;
    /// The slice as mutable f32 (`None` in f64).
    fn as_f32_mut(s: &mut [Self]) -> Option<&mut [f32]>;
}

impl Act for f32 {
    fn as_f32(s: &[f32]) -> Option<&[f32]> {
        Some(s)
    }
    fn as_f32_mut(s: &mut [f32]) -> Option<&mut [f32]> {
        Some(s)
    }
    #[inline(always)]
    fn apply(self, act: Activation) -> f32 {
        match act {
            Activation::Relu => self.max(0.0),
            Activation::Elu => {
                if self.is_sign_positive() {
                    self
                } else {
                    self.exp() - 1.0
                }
            }
            Activation::Gelu => super::fastmath::gelu(self),
        }
    }
}

impl Act for f64 {
    fn as_f32(_: &[f64]) -> Option<&[f32]> {
        None
    }
    fn as_f32_mut(_: &mut [f64]) -> Option<&mut [f32]> {
        None
    }
    #[inline(always)]
    fn apply(self, act: Activation) -> f64 {
        match act {
            Activation::Relu => self.max(0.0),
            Activation::Elu => {
                if self.is_sign_positive() {
                    self
                } else {
                    self.exp() - 1.0
                }
            }
            Activation::Gelu => {
                (candle_core::cpu::erf::erf_f64(self * std::f64::consts::FRAC_1_SQRT_2) + 1.0)
                    * 0.5
                    * self
            }
        }
    }
}

/// The element functions of the LSTM, attention, norm and reduction kernels.
pub(crate) trait Float: candle_core::WithDType + Act {
    fn exp(self) -> Self;
    fn tanh(self) -> Self;
    fn max(self, other: Self) -> Self;
    /// libm's (as candle's `cos` and `sin` ops).
    fn cos_sin(self) -> (Self, Self);
    #[inline(always)]
    fn sigmoid(self) -> Self {
        Self::one() / (Self::one() + Float::exp(Self::zero() - self))
    }
}

impl Float for f32 {
    #[inline(always)]
    fn exp(self) -> f32 {
        super::fastmath::exp(self)
    }
    #[inline(always)]
    fn tanh(self) -> f32 {
        super::fastmath::tanh(self)
    }
    #[inline(always)]
    fn sigmoid(self) -> f32 {
        super::fastmath::sigmoid(self)
    }
    #[inline(always)]
    fn max(self, other: f32) -> f32 {
        f32::max(self, other)
    }
    fn cos_sin(self) -> (f32, f32) {
        (self.cos(), self.sin())
    }
}

impl Float for f64 {
    fn exp(self) -> f64 {
        f64::exp(self)
    }
    fn tanh(self) -> f64 {
        f64::tanh(self)
    }
    fn max(self, other: f64) -> f64 {
        f64::max(self, other)
    }
    fn cos_sin(self) -> (f64, f64) {
        (self.cos(), self.sin())
    }
}
