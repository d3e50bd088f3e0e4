//! OpenFOAM runs with FE_DIVBYZERO | FE_INVALID | FE_OVERFLOW trapping (FOAM_SIGFPE), while
//! the kernels compute branch-free, e.g. exp of a large negative argument in lanes that are
//! then masked out: harmless without traps, SIGFPE with them. Every fallible call therefore
//! masks the traps while it runs ([`crate::error::guard`]), and the bridge's rayon workers
//! mask them for good ([`crate::pool`]).

use std::ffi::c_int;

/// Storage for a C `fenv_t` (32 bytes on x86-64 glibc; generous for other targets).
#[repr(C, align(16))]
struct FpEnv([u8; 128]);

extern "C" {
    fn feholdexcept(envp: *mut FpEnv) -> c_int;
    fn fesetenv(envp: *const FpEnv) -> c_int;
}

/// Masks floating-point traps while alive and restores the caller's environment (traps
/// and flags) on drop.
pub struct FpTrapsMasked(FpEnv);

impl FpTrapsMasked {
    pub fn new() -> Self {
        let mut env = FpEnv([0; 128]);
        // SAFETY: `env` is large enough and aligned for fenv_t; feholdexcept only writes it.
        unsafe { feholdexcept(&mut env) };
        FpTrapsMasked(env)
    }
}

impl Default for FpTrapsMasked {
    fn default() -> Self {
        Self::new()
    }
}

impl Drop for FpTrapsMasked {
    fn drop(&mut self) {
        // SAFETY: restores the environment that feholdexcept saved in `self.0`.
        unsafe { fesetenv(&self.0) };
    }
}
