//! The initial velocity fields a block may carry instead of a uniform velocity: the
//! Taylor–Green vortex (with the pressure that goes with it) and the Kelvin–Helmholtz shear
//! layers.

use crate::error::EngineError;
use crate::particles::Vector;
use crate::reference::{ShearLayers, TaylorGreen};

/// An initial velocity field over a block.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum VelocityField {
    /// The Taylor–Green vortex of amplitude U filling a square 2D block (its side is the
    /// period, its lower corner the origin); see [`crate::reference::taylor_green`]. A liquid
    /// starts with the vortex's pressure too (through the Tait density), so that no acoustic
    /// wave is launched at t = 0.
    TaylorGreen { amplitude: f64 },
    /// Two shear layers across a 2D block, seeded with one sinusoidal v_y mode (Kelvin–Helmholtz);
    /// see [`crate::reference::kelvin_helmholtz::ShearLayers`]. The pressure is the block's.
    ShearLayers {
        speed_difference: f64,
        thickness: f64,
        seed_amplitude: f64,
        seed_modes: u32,
    },
}

impl VelocityField {
    /// The vortex of a block with lower corner `min` and side `side`.
    fn vortex<const D: usize>(
        amplitude: f64,
        min: &Vector<D>,
        side: f64,
    ) -> Result<TaylorGreen, EngineError> {
        if D != 2 {
            return Err(EngineError::InvalidScene(
                "the Taylor–Green vortex needs 2 dimensions".into(),
            ));
        }
        Ok(TaylorGreen {
            u0: amplitude,
            reynolds: f64::INFINITY, // t = 0: the decay does not matter
            period: side,
            origin: [min[0], min[1]],
        })
    }

    /// The velocity at `x` in a block with lower corner `min` and extent `size`.
    pub(super) fn velocity<const D: usize>(
        &self,
        x: &Vector<D>,
        min: &Vector<D>,
        size: &Vector<D>,
    ) -> Result<Vector<D>, EngineError> {
        let v = match *self {
            VelocityField::TaylorGreen { amplitude } => {
                Self::vortex(amplitude, min, size[0])?.velocity([x[0], x[1]], 0.0)
            }
            VelocityField::ShearLayers { .. } => {
                self.shear_layers(min, size)?.velocity([x[0], x[1]])
            }
        };
        Ok(Vector::<D>::from_iterator(v))
    }

    /// The shear layers of a 2D block with lower corner `min` and extent `size`.
    fn shear_layers<const D: usize>(
        &self,
        min: &Vector<D>,
        size: &Vector<D>,
    ) -> Result<ShearLayers, EngineError> {
        let VelocityField::ShearLayers {
            speed_difference,
            thickness,
            seed_amplitude,
            seed_modes,
        } = *self
        else {
            unreachable!("shear_layers of another field")
        };
        if D != 2 {
            return Err(EngineError::InvalidScene(
                "the shear layers need 2 dimensions".into(),
            ));
        }
        Ok(ShearLayers {
            speed_difference,
            thickness,
            seed_amplitude,
            seed_modes,
            origin: [min[0], min[1]],
            size: [size[0], size[1]],
        })
    }

    /// The pressure at `x` that goes with the field in a fluid of density `rho`, relative to
    /// the block's.
    pub(super) fn pressure<const D: usize>(
        &self,
        x: &Vector<D>,
        min: &Vector<D>,
        side: f64,
        rho: f64,
    ) -> Result<f64, EngineError> {
        match *self {
            VelocityField::TaylorGreen { amplitude } => {
                Ok(Self::vortex(amplitude, min, side)?.pressure(rho, [x[0], x[1]], 0.0))
            }
            // Parallel streams are in equilibrium at uniform pressure.
            VelocityField::ShearLayers { .. } => Ok(0.0),
        }
    }
}
