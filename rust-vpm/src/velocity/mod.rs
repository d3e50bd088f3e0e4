//! The velocity evaluation: û and ∇û induced by the particles at any points (Eqs. 9, 25),
//! by direct summation or the adaptive fast multipole method, and ∂û/∂t at fixed points by
//! the chain rule through the moving particles (Eqs. 20–22, [`rate`]).

pub mod direct;
pub mod evaluate;
pub mod fmm;
pub mod kernel;
pub mod options;
pub mod rate;
pub mod result;
