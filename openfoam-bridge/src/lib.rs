//! C ABI of rust-vpm for the OpenFOAM split-velocity solvers; the declarations are in
//! `include/vpm_bridge.h`, which documents every call.
//!
//! Conventions: every call returns [`VPM_OK`] or an error status, and on error leaves a
//! message naming what and where in a thread-local buffer read by [`vpm_last_error`].
//! Every body runs under `catch_unwind`, so a Rust panic becomes [`VPM_PANIC`] and never
//! unwinds into C++. Arrays are plain `double*` of the stated length, owned by the caller.
//!
//! This is the only module of the project with `unsafe`: raw pointers from C.

// The exported functions take raw pointers from C and check them (null, lengths) before
// use; marking them `unsafe fn` would change nothing for their C callers.
#![allow(clippy::not_unsafe_ptr_arg_deref)]

use rust_vpm::coupling::seeding::seeder::Seeder;
use rust_vpm::coupling::sources::points::PointSet;
use rust_vpm::coupling::sources::segments::SegmentSet;
use rust_vpm::coupling::sources::Wants;
use rust_vpm::{io, Coupler, CouplerState, CouplingConfig, ExternalVelocity, Particles, VpmError};
use std::cell::RefCell;
use std::ffi::{c_char, c_int, c_uchar, c_void, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;
use std::sync::Mutex;

/// Success.
pub const VPM_OK: c_int = 0;
/// Bad input or a failed computation; see [`vpm_last_error`].
pub const VPM_ERROR: c_int = 1;
/// A bug: a Rust panic was caught at the boundary; see [`vpm_last_error`].
pub const VPM_PANIC: c_int = 2;

/// Bits of `wants` in [`vpm_point_set_create`].
pub const VPM_WANT_GRADIENT: c_int = 1;
pub const VPM_WANT_LAPLACIAN: c_int = 2;
pub const VPM_WANT_VORTICITY: c_int = 4;

thread_local! {
    static LAST_ERROR: RefCell<CString> = RefCell::new(CString::default());
}

fn set_error(msg: String) {
    let c = CString::new(msg.replace('\0', " ")).unwrap_or_default();
    LAST_ERROR.with(|e| *e.borrow_mut() = c);
}

/// The message of the last failed call on this thread ("" if none). Valid until the next
/// failing call on the same thread.
#[no_mangle]
pub extern "C" fn vpm_last_error() -> *const c_char {
    LAST_ERROR.with(|e| e.borrow().as_ptr())
}

/// Errors of the boundary itself (bad pointers, unknown ids) or of the library.
enum Failure {
    Vpm(VpmError),
    Arg(String),
}

impl From<VpmError> for Failure {
    fn from(e: VpmError) -> Self {
        Failure::Vpm(e)
    }
}

type Outcome = std::result::Result<(), Failure>;

/// Storage for a C `fenv_t` (32 bytes on x86-64 glibc; generous for other targets).
#[repr(C, align(16))]
struct FpEnv([u8; 128]);

extern "C" {
    fn feholdexcept(envp: *mut FpEnv) -> c_int;
    fn fesetenv(envp: *const FpEnv) -> c_int;
}

/// Masks floating-point traps while alive and restores the caller's environment (traps
/// and flags) on drop. OpenFOAM runs with FE_DIVBYZERO | FE_INVALID | FE_OVERFLOW trapping
/// (FOAM_SIGFPE), while the kernels compute branch-free, e.g. exp of a large negative
/// argument in lanes that are then masked out: harmless without traps, SIGFPE with them.
struct FpTrapsMasked(FpEnv);

impl FpTrapsMasked {
    fn new() -> Self {
        let mut env = FpEnv([0; 128]);
        // SAFETY: `env` is large enough and aligned for fenv_t.
        unsafe { feholdexcept(&mut env) };
        FpTrapsMasked(env)
    }
}

impl Drop for FpTrapsMasked {
    fn drop(&mut self) {
        // SAFETY: restores the environment saved by feholdexcept.
        unsafe { fesetenv(&self.0) };
    }
}

/// rayon's workers inherit the FP environment of the thread that starts them, which might
/// trap; make each one mask traps for good when it starts.
fn start_thread_pool() {
    let _ = rayon::ThreadPoolBuilder::new().start_handler(|_| std::mem::forget(FpTrapsMasked::new())).build_global();
}

/// Run `body`, turning errors and panics into a status and a message prefixed by `call`.
fn guard(call: &str, body: impl FnOnce() -> Outcome) -> c_int {
    let _fp = FpTrapsMasked::new();
    match catch_unwind(AssertUnwindSafe(body)) {
        Ok(Ok(())) => VPM_OK,
        Ok(Err(Failure::Vpm(e))) => {
            set_error(format!("{call}: {e}"));
            VPM_ERROR
        }
        Ok(Err(Failure::Arg(m))) => {
            set_error(format!("{call}: {m}"));
            VPM_ERROR
        }
        Err(p) => {
            let what = p
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| p.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            set_error(format!("{call}: internal error (please report): {what}"));
            VPM_PANIC
        }
    }
}

/// The opaque solver handle.
pub struct VpmSolver {
    coupler: Coupler,
    nu: f64,
    point_sets: Vec<PointSet>,
    segment_sets: Vec<SegmentSet>,
    /// The seeding line, once `vpm_seeding_create` has been called on a file with `[seeding]`.
    seeder: Option<Seeder>,
    /// Whether ν∇²û is evaluated (`[sources] laplacian`).
    laplacian: bool,
    /// Points evaluated since the start, by what was evaluated at them: the log's proof
    /// that a component that is off costs nothing.
    counts: Counts,
}

/// Evaluations since the start (points, summed over updates).
#[derive(Debug, Clone, Copy, Default)]
struct Counts {
    velocity: u64,
    gradient: u64,
    laplacian: u64,
    vorticity: u64,
}

impl Counts {
    fn add(&mut self, n: usize, w: Wants) {
        let n = n as u64;
        self.velocity += n;
        self.gradient += if w.gradient { n } else { 0 };
        self.laplacian += if w.laplacian { n } else { 0 };
        self.vorticity += if w.vorticity { n } else { 0 };
    }
}

fn arg<'a, T>(p: *const T, name: &str) -> std::result::Result<&'a T, Failure> {
    // SAFETY: the caller passes a pointer from vpm_create (or to a live object) or null.
    unsafe { p.as_ref() }.ok_or_else(|| Failure::Arg(format!("argument `{name}` is null")))
}

fn arg_mut<'a, T>(p: *mut T, name: &str) -> std::result::Result<&'a mut T, Failure> {
    // SAFETY: as in `arg`; the C side does not share a handle between threads.
    unsafe { p.as_mut() }.ok_or_else(|| Failure::Arg(format!("argument `{name}` is null")))
}

fn slice<'a>(p: *const f64, n: usize, name: &str) -> std::result::Result<&'a [f64], Failure> {
    if n == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return Err(Failure::Arg(format!("array `{name}` is null but {n} values were promised")));
    }
    // SAFETY: the caller promises `n` readable doubles at `p`.
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

fn slice_mut<'a>(p: *mut f64, n: usize, name: &str) -> std::result::Result<&'a mut [f64], Failure> {
    if n == 0 {
        return Ok(&mut []);
    }
    if p.is_null() {
        return Err(Failure::Arg(format!("array `{name}` is null but {n} values were promised")));
    }
    // SAFETY: the caller promises `n` writable doubles at `p`, not aliased by other arguments.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

/// An optional output array: null means "not wanted".
fn maybe_mut<'a>(p: *mut f64, n: usize) -> Option<&'a mut [f64]> {
    // SAFETY: as in `slice_mut`.
    (!p.is_null()).then(|| unsafe { std::slice::from_raw_parts_mut(p, n) })
}

fn path_arg(p: *const c_char, name: &str) -> std::result::Result<PathBuf, Failure> {
    if p.is_null() {
        return Err(Failure::Arg(format!("path `{name}` is null")));
    }
    // SAFETY: the caller passes a NUL-terminated string.
    let s = unsafe { CStr::from_ptr(p) };
    Ok(PathBuf::from(s.to_str().map_err(|_| Failure::Arg(format!("path `{name}` is not UTF-8")))?))
}

fn columns(
    n: usize,
    x: *const f64,
    y: *const f64,
    g: *const f64,
    s: *const f64,
) -> std::result::Result<Particles, Failure> {
    Ok(Particles::from_columns(
        slice(x, n, "x")?.to_vec(),
        slice(y, n, "y")?.to_vec(),
        slice(g, n, "gamma")?.to_vec(),
        slice(s, n, "sigma")?.to_vec(),
    )?)
}

/// Create a solver from a coupling file (`constant/vpmProperties.toml`), with the CFD's
/// laminar viscosity `nu` (m²/s) and the run's duration (s). Writes the handle to `*out`.
#[no_mangle]
pub extern "C" fn vpm_create(path: *const c_char, nu: f64, duration: f64, out: *mut *mut VpmSolver) -> c_int {
    guard("vpm_create", || {
        start_thread_pool();
        let out = arg_mut(out, "out")?;
        *out = std::ptr::null_mut();
        let path = path_arg(path, "path")?;
        let config = CouplingConfig::from_file(&path)?;
        let laplacian = config.wants_laplacian(nu);
        let coupler = Coupler::new(config, nu, duration)?;
        *out = Box::into_raw(Box::new(VpmSolver {
            coupler,
            nu,
            point_sets: Vec::new(),
            segment_sets: Vec::new(),
            seeder: None,
            laplacian,
            counts: Counts::default(),
        }));
        Ok(())
    })
}

/// Free a solver (null is ignored).
#[no_mangle]
pub extern "C" fn vpm_destroy(solver: *mut VpmSolver) {
    if !solver.is_null() {
        // SAFETY: `solver` came from vpm_create and is not used again.
        let _ = catch_unwind(AssertUnwindSafe(|| drop(unsafe { Box::from_raw(solver) })));
    }
}

/// The active components (FMM tolerance, diffusion, remeshing, free stream).
fn components(s: &VpmSolver) -> String {
    let c = &s.coupler;
    let cfg = c.config();
    let on = |b: bool| if b { "on" } else { "off" };
    format!(
        "FMM tol {:.1e} ({:?}), PSE diffusion {}, remesh {}, free stream {}, Laplacian of u^ {}, energy source {} \
         (compressible only), seeding {}, particle output {}",
        cfg.fmm.tol,
        cfg.fmm.method,
        match c.diffusion() {
            Some(d) => format!("on (nu {})", d.nu),
            None => "off".into(),
        },
        if cfg.remesh.rotation > 0.0 { format!("every {} rad of rotation", cfg.remesh.rotation) } else { "off".into() },
        cfg.free_stream.map_or("none".into(), |f| format!("({}, {})", f.u, f.v)),
        on(s.laplacian),
        on(cfg.wants_energy_source()),
        cfg.seeding.map_or("off".into(), |sd| format!("on (line {:?}, every {} steps)", sd.line, sd.every)),
        on(cfg.output.particles),
    )
}

/// Whether a component is on: `what` is "laplacian", "energy", "particle_output" or
/// "seeding"; writes 1 or 0 to `*yes`.
#[no_mangle]
pub extern "C" fn vpm_wants(solver: *const VpmSolver, what: *const c_char, yes: *mut c_int) -> c_int {
    guard("vpm_wants", || {
        let s = arg(solver, "solver")?;
        let name = path_arg(what, "what")?;
        let cfg = s.coupler.config();
        let on = match name.to_str().unwrap_or("") {
            "laplacian" => s.laplacian,
            "energy" => cfg.wants_energy_source(),
            "particle_output" => cfg.output.particles,
            "seeding" => cfg.seeding.is_some(),
            other => {
                return Err(Failure::Arg(format!(
                    "unknown component `{other}` (laplacian, energy, particle_output, seeding)"
                )))
            }
        };
        *arg_mut(yes, "yes")? = c_int::from(on);
        Ok(())
    })
}

/// What was evaluated since the start, one line: the points at which û, its gradient, its
/// Laplacian and the particle vorticity were evaluated.
#[no_mangle]
pub extern "C" fn vpm_counters(solver: *const VpmSolver, buf: *mut c_char, len: usize) -> c_int {
    guard("vpm_counters", || {
        let c = arg(solver, "solver")?.counts;
        copy_out(
            &format!(
                "u^ at {} points, grad u^ at {}, Lap u^ at {}, omega^ at {}",
                c.velocity, c.gradient, c.laplacian, c.vorticity
            ),
            buf,
            len,
        )
    })
}

/// Write `text` NUL-terminated into `buf` of `len` bytes (truncated if needed).
fn copy_out(text: &str, buf: *mut c_char, len: usize) -> Outcome {
    if buf.is_null() || len == 0 {
        return Err(Failure::Arg("buffer is null or empty".into()));
    }
    let bytes = text.as_bytes();
    let k = bytes.len().min(len - 1);
    // SAFETY: `buf` has `len` writable bytes.
    unsafe {
        std::ptr::copy_nonoverlapping(bytes.as_ptr(), buf.cast::<u8>(), k);
        *buf.add(k) = 0;
    }
    Ok(())
}

/// A one-line description: particle count, σ, spacing and the active components, written
/// NUL-terminated into `buf` of `len` bytes (truncated if needed).
#[no_mangle]
pub extern "C" fn vpm_describe(solver: *const VpmSolver, buf: *mut c_char, len: usize) -> c_int {
    guard("vpm_describe", || {
        let s = arg(solver, "solver")?;
        let (c, cfg) = (&s.coupler, s.coupler.config());
        let text = format!(
            "{} particles (sigma {} m, spacing {} m), {}",
            c.particles().len(),
            cfg.particles.sigma(),
            cfg.particles.spacing,
            components(s)
        );
        copy_out(&text, buf, len)
    })
}

/// The active components alone (for a per-step log line), as `vpm_describe`.
#[no_mangle]
pub extern "C" fn vpm_components(solver: *const VpmSolver, buf: *mut c_char, len: usize) -> c_int {
    guard("vpm_components", || copy_out(&components(arg(solver, "solver")?), buf, len))
}

/// Number of particles.
#[no_mangle]
pub extern "C" fn vpm_particle_count(solver: *const VpmSolver, n: *mut usize) -> c_int {
    guard("vpm_particle_count", || {
        *arg_mut(n, "n")? = arg(solver, "solver")?.coupler.particles().len();
        Ok(())
    })
}

/// Number of particles removed so far because they left the mesh.
#[no_mangle]
pub extern "C" fn vpm_removed_count(solver: *const VpmSolver, n: *mut usize) -> c_int {
    guard("vpm_removed_count", || {
        *arg_mut(n, "n")? = arg(solver, "solver")?.coupler.removed_total();
        Ok(())
    })
}

/// Total circulation of the particles, sum of Gamma (m²/s).
#[no_mangle]
pub extern "C" fn vpm_circulation(solver: *const VpmSolver, gamma: *mut f64) -> c_int {
    guard("vpm_circulation", || {
        *arg_mut(gamma, "gamma")? = arg(solver, "solver")?.coupler.particles().total_circulation();
        Ok(())
    })
}

/// Number of remeshes so far.
#[no_mangle]
pub extern "C" fn vpm_remesh_count(solver: *const VpmSolver, n: *mut usize) -> c_int {
    guard("vpm_remesh_count", || {
        *arg_mut(n, "n")? = arg(solver, "solver")?.coupler.remeshes();
        Ok(())
    })
}

/// Whether the coupling file has a `[seeding]` table (1) or not (0).
#[no_mangle]
pub extern "C" fn vpm_has_seeding(solver: *const VpmSolver, yes: *mut c_int) -> c_int {
    guard("vpm_has_seeding", || {
        *arg_mut(yes, "yes")? = c_int::from(arg(solver, "solver")?.coupler.config().seeding.is_some());
        Ok(())
    })
}

/// Set up the seeding line on a mesh of `n` cells with centres (x, y) and sizes (m); writes
/// the number of cells whose vorticity each seeding needs to `*band` (their indices:
/// `vpm_seeding_band`). An error if the file has no `[seeding]` or the line leaves the mesh.
#[no_mangle]
pub extern "C" fn vpm_seeding_create(
    solver: *mut VpmSolver,
    n: usize,
    x: *const f64,
    y: *const f64,
    size: *const f64,
    band: *mut usize,
) -> c_int {
    guard("vpm_seeding_create", || {
        let s = arg_mut(solver, "solver")?;
        let band = arg_mut(band, "band")?;
        let cfg = s.coupler.config();
        let seeding = cfg.seeding.ok_or_else(|| Failure::Arg("the coupling file has no [seeding] table".into()))?;
        let (h, sigma) = (cfg.particles.spacing, cfg.particles.sigma());
        let seeder = Seeder::new(seeding, h, sigma, slice(x, n, "x")?, slice(y, n, "y")?, slice(size, n, "size")?)?;
        *band = seeder.band().len();
        s.seeder = Some(seeder);
        Ok(())
    })
}

fn seeder_of(s: &VpmSolver) -> std::result::Result<&Seeder, Failure> {
    s.seeder.as_ref().ok_or_else(|| Failure::Arg("no seeding line: call vpm_seeding_create first".into()))
}

/// The cell indices (into the mesh passed to `vpm_seeding_create`) of the band, `n` of them.
#[no_mangle]
pub extern "C" fn vpm_seeding_band(solver: *const VpmSolver, n: usize, cells: *mut usize) -> c_int {
    guard("vpm_seeding_band", || {
        let band = seeder_of(arg(solver, "solver")?)?.band();
        if n != band.len() {
            return Err(Failure::Arg(format!("the band has {} cells, {n} asked for", band.len())));
        }
        if n > 0 && cells.is_null() {
            return Err(Failure::Arg("array `cells` is null".into()));
        }
        // SAFETY: the caller promises `n` writable size_t at `cells`.
        let out = if n == 0 { &mut [][..] } else { unsafe { std::slice::from_raw_parts_mut(cells, n) } };
        out.copy_from_slice(band);
        Ok(())
    })
}

/// The vortex peak |ω̃| (1/s) the relative threshold refers to: the largest on the mesh at
/// the start (the running peak on the line is used when larger).
#[no_mangle]
pub extern "C" fn vpm_seeding_reference(solver: *mut VpmSolver, peak: f64) -> c_int {
    guard("vpm_seeding_reference", || {
        let s = arg_mut(solver, "solver")?;
        let sd =
            s.seeder.as_mut().ok_or_else(|| Failure::Arg("no seeding line: call vpm_seeding_create first".into()))?;
        Ok(sd.set_reference_peak(peak)?)
    })
}

/// Whether step `step` (1, 2, … since the start of the run) is a seeding step (`every`).
#[no_mangle]
pub extern "C" fn vpm_seeding_due(solver: *const VpmSolver, step: usize, yes: *mut c_int) -> c_int {
    guard("vpm_seeding_due", || {
        let due = seeder_of(arg(solver, "solver")?)?.due(step);
        *arg_mut(yes, "yes")? = c_int::from(due);
        Ok(())
    })
}

/// Seed from the mesh vorticity ω̃ (1/s) at the band's `n` cells, time step `dt` (s) (for
/// the check h = u_ref dt, Eq. 26): the new particles join the solver; `*seeded` gets their
/// number. The caller then transfers their velocity and flux from ũ and φ̃.
#[no_mangle]
pub extern "C" fn vpm_seed(solver: *mut VpmSolver, dt: f64, n: usize, omega: *const f64, seeded: *mut usize) -> c_int {
    guard("vpm_seed", || {
        let s = arg_mut(solver, "solver")?;
        let seeded = arg_mut(seeded, "seeded")?;
        *seeded = 0;
        let h = s.coupler.config().particles.spacing;
        let seeder =
            s.seeder.as_mut().ok_or_else(|| Failure::Arg("no seeding line: call vpm_seeding_create first".into()))?;
        seeder.check_dt(h, dt)?;
        let p = seeder.seed(slice(omega, n, "omega")?)?;
        if !p.is_empty() {
            s.coupler.add_particles(&p)?;
        }
        *seeded = p.len();
        Ok(())
    })
}

/// Seeding counters: attempts, particles at the last attempt, in total, and the total
/// circulation seeded (m²/s).
#[no_mangle]
pub extern "C" fn vpm_seeding_counts(
    solver: *const VpmSolver,
    attempts: *mut usize,
    last: *mut usize,
    total: *mut usize,
    gamma: *mut f64,
) -> c_int {
    guard("vpm_seeding_counts", || {
        let (a, l, t, g) = seeder_of(arg(solver, "solver")?)?.counts();
        *arg_mut(attempts, "attempts")? = a;
        *arg_mut(last, "last")? = l;
        *arg_mut(total, "total")? = t;
        *arg_mut(gamma, "gamma")? = g;
        Ok(())
    })
}

/// Copy the particles into arrays of length `n` (must equal the particle count).
#[no_mangle]
pub extern "C" fn vpm_get_particles(
    solver: *const VpmSolver,
    n: usize,
    x: *mut f64,
    y: *mut f64,
    gamma: *mut f64,
    sigma: *mut f64,
) -> c_int {
    guard("vpm_get_particles", || {
        let p = arg(solver, "solver")?.coupler.particles();
        if n != p.len() {
            return Err(VpmError::LengthMismatch { what: "particle arrays", got: n, expected: p.len() }.into());
        }
        slice_mut(x, n, "x")?.copy_from_slice(&p.x);
        slice_mut(y, n, "y")?.copy_from_slice(&p.y);
        slice_mut(gamma, n, "gamma")?.copy_from_slice(&p.gamma);
        slice_mut(sigma, n, "sigma")?.copy_from_slice(&p.sigma);
        Ok(())
    })
}

/// Append `n` particles (positions m, circulations m²/s, cores m); all or none.
#[no_mangle]
pub extern "C" fn vpm_add_particles(
    solver: *mut VpmSolver,
    n: usize,
    x: *const f64,
    y: *const f64,
    gamma: *const f64,
    sigma: *const f64,
) -> c_int {
    guard("vpm_add_particles", || {
        let s = arg_mut(solver, "solver")?;
        let p = columns(n, x, y, gamma, sigma)?;
        Ok(s.coupler.add_particles(&p)?)
    })
}

/// Write the particles to a CSV file `x,y,gamma,sigma` (atomically: a temporary file renamed).
#[no_mangle]
pub extern "C" fn vpm_write_particles(solver: *const VpmSolver, path: *const c_char) -> c_int {
    guard("vpm_write_particles", || {
        let s = arg(solver, "solver")?;
        Ok(io::write_particles_csv(&path_arg(path, "path")?, s.coupler.particles())?)
    })
}

/// Write the restart state (remeshing clock, counters, seeder's peak) as TOML, atomically.
#[no_mangle]
pub extern "C" fn vpm_write_state(solver: *const VpmSolver, path: *const c_char) -> c_int {
    guard("vpm_write_state", || {
        let s = arg(solver, "solver")?;
        let mut state = s.coupler.state();
        if let Some(sd) = &s.seeder {
            sd.save(&mut state);
        }
        Ok(state.write(&path_arg(path, "path")?)?)
    })
}

/// Read a restart state written by `vpm_write_state` (after `vpm_seeding_create`, if any).
#[no_mangle]
pub extern "C" fn vpm_read_state(solver: *mut VpmSolver, path: *const c_char) -> c_int {
    guard("vpm_read_state", || {
        let s = arg_mut(solver, "solver")?;
        let state = CouplerState::read(&path_arg(path, "path")?)?;
        s.coupler.set_state(&state)?;
        if let Some(sd) = s.seeder.as_mut() {
            sd.restore(&state);
        }
        Ok(())
    })
}

/// Replace the particles by those of a CSV or .npy file written by `vpm_write_particles`
/// or the `vpm` tool (a restart).
#[no_mangle]
pub extern "C" fn vpm_read_particles(solver: *mut VpmSolver, path: *const c_char) -> c_int {
    guard("vpm_read_particles", || {
        let s = arg_mut(solver, "solver")?;
        let p = io::read_particles(&path_arg(path, "path")?)?;
        Ok(s.coupler.set_particles(p)?)
    })
}

/// The CFD's remaining velocity ũ at `n` points: fills `u`, `v` (m/s) and `inside`
/// (1 where the point is in the mesh, 0 outside). Returns 0 on success.
pub type VpmSampler = Option<
    unsafe extern "C" fn(
        ctx: *mut c_void,
        n: usize,
        x: *const f64,
        y: *const f64,
        u: *mut f64,
        v: *mut f64,
        inside: *mut c_uchar,
    ) -> c_int,
>;

/// ũ from the C side, with the free stream where a point is outside the mesh.
struct MeshVelocity {
    sample: unsafe extern "C" fn(*mut c_void, usize, *const f64, *const f64, *mut f64, *mut f64, *mut c_uchar) -> c_int,
    ctx: *mut c_void,
    free_stream: Option<(f64, f64)>,
    /// The first failure; the step is then rejected.
    failure: Mutex<Option<String>>,
}

// SAFETY: the stepper calls `velocity` from the calling thread only (between its parallel
// sections); the context pointer is never used concurrently.
unsafe impl Sync for MeshVelocity {}

impl MeshVelocity {
    /// Sample at the points; returns the inside flags.
    fn sample(&self, x: &[f64], y: &[f64], u: &mut [f64], v: &mut [f64]) -> Vec<u8> {
        let n = x.len();
        let mut inside = vec![0u8; n];
        // SAFETY: all arrays have length n; the callback was given by the caller of vpm_advance.
        let rc = unsafe {
            (self.sample)(self.ctx, n, x.as_ptr(), y.as_ptr(), u.as_mut_ptr(), v.as_mut_ptr(), inside.as_mut_ptr())
        };
        if rc != 0 {
            self.fail(format!("the mesh velocity sampler returned {rc}"));
        }
        inside
    }

    fn fail(&self, msg: String) {
        let mut f = self.failure.lock().unwrap_or_else(|e| e.into_inner());
        f.get_or_insert(msg);
    }
}

impl ExternalVelocity for MeshVelocity {
    fn velocity(&self, x: &[f64], y: &[f64], _t: f64, u: &mut [f64], v: &mut [f64]) {
        let inside = self.sample(x, y, u, v);
        for k in 0..x.len() {
            if inside[k] == 0 {
                match self.free_stream {
                    Some((fu, fv)) => (u[k], v[k]) = (fu, fv),
                    None => {
                        self.fail(format!(
                            "particle {k} is outside the mesh at ({:.6}, {:.6}) during an RK4 stage and \
                             vpmProperties.toml has no [free_stream] to give it",
                            x[k], y[k]
                        ));
                        (u[k], v[k]) = (f64::NAN, f64::NAN);
                    }
                }
            }
        }
    }
}

/// Advance the particles from `t` to `t + dt` (s): RK4 (Eq. 7) with PSE (Eq. 8), moving
/// with û_p plus ũ from `sampler`; then remove the particles the sampler finds outside the
/// mesh. On error the particles are left at time `t`.
#[no_mangle]
pub extern "C" fn vpm_advance(solver: *mut VpmSolver, t: f64, dt: f64, sampler: VpmSampler, ctx: *mut c_void) -> c_int {
    guard("vpm_advance", || {
        let s = arg_mut(solver, "solver")?;
        let sample = sampler.ok_or_else(|| Failure::Arg("sampler is null".into()))?;
        let mesh = MeshVelocity {
            sample,
            ctx,
            free_stream: s.coupler.config().free_stream.map(|f| (f.u, f.v)),
            failure: Mutex::new(None),
        };
        let before = s.coupler.particles().clone();
        let stepped = s.coupler.advance(t, dt, &mesh);
        if let Some(m) = mesh.failure.lock().unwrap_or_else(|e| e.into_inner()).take() {
            s.coupler.set_particles(before)?;
            return Err(Failure::Arg(m));
        }
        stepped?;
        // A particle that went non-finite stops the run here, named, with the particles
        // of the start of the step kept
        if let Err(e) = s.coupler.particles().validate() {
            let at = match &e {
                VpmError::InvalidParticle { index, .. } if *index < before.len() => {
                    format!(
                        " (it was at ({}, {}) with gamma {} at t = {t})",
                        before.x[*index], before.y[*index], before.gamma[*index]
                    )
                }
                _ => String::new(),
            };
            s.coupler.set_particles(before)?;
            return Err(Failure::Arg(format!("the particle step from t = {t} went wrong: {e}{at}")));
        }
        let p = s.coupler.particles();
        let n = p.len();
        let (mut u, mut v) = (vec![0.0; n], vec![0.0; n]);
        let inside = mesh.sample(&p.x, &p.y, &mut u, &mut v);
        if let Some(m) = mesh.failure.lock().unwrap_or_else(|e| e.into_inner()).take() {
            s.coupler.set_particles(before)?;
            return Err(Failure::Arg(m));
        }
        let keep: Vec<bool> = inside.iter().map(|&f| f != 0).collect();
        s.coupler.remove(&keep)?;
        // The rates at t + dt, for ∂û/∂t by the chain rule (Eqs. 20–22).
        let kept = |w: &[f64]| w.iter().zip(&keep).filter(|(_, &k)| k).map(|(x, _)| *x).collect::<Vec<f64>>();
        Ok(s.coupler.update_rates(&kept(&u), &kept(&v))?)
    })
}

/// û (m/s) at `m` points, and where the pointers are not null: ∇û as `grad[4k..4k+4]` =
/// (∂û/∂x, ∂û/∂y, ∂v̂/∂x, ∂v̂/∂y) (1/s), ω̂ (1/s), ∇²û (1/(m s)).
#[no_mangle]
pub extern "C" fn vpm_induce(
    solver: *const VpmSolver,
    m: usize,
    x: *const f64,
    y: *const f64,
    u: *mut f64,
    v: *mut f64,
    grad: *mut f64,
    omega: *mut f64,
    lap_x: *mut f64,
    lap_y: *mut f64,
) -> c_int {
    guard("vpm_induce", || {
        let s = arg(solver, "solver")?;
        let (x, y) = (slice(x, m, "x")?, slice(y, m, "y")?);
        let p = s.coupler.particles();
        let ev = rust_vpm::induce(p, x, y, &s.coupler.eval_options(!grad.is_null()))?.induced;
        slice_mut(u, m, "u")?.copy_from_slice(&ev.u);
        slice_mut(v, m, "v")?.copy_from_slice(&ev.v);
        if let (Some(out), Some(g)) = (maybe_mut(grad, 4 * m), ev.gradient.as_ref()) {
            for k in 0..m {
                out[4 * k..4 * k + 4].copy_from_slice(&[g.dudx[k], g.dudy[k], g.dvdx[k], g.dvdy[k]]);
            }
        }
        let tol = s.coupler.config().fmm.tol;
        if let Some(out) = maybe_mut(omega, m) {
            out.copy_from_slice(&rust_vpm::vorticity_at(p, x, y, tol)?);
        }
        if !lap_x.is_null() || !lap_y.is_null() {
            let (lx, ly) = rust_vpm::laplacian_at(p, x, y, tol)?;
            slice_mut(lap_x, m, "lap_x")?.copy_from_slice(&lx);
            slice_mut(lap_y, m, "lap_y")?.copy_from_slice(&ly);
        }
        Ok(())
    })
}

fn point_set(s: &VpmSolver, id: usize) -> std::result::Result<&PointSet, Failure> {
    s.point_sets.get(id).ok_or_else(|| Failure::Arg(format!("no point set {id} (there are {})", s.point_sets.len())))
}

fn segment_set(s: &VpmSolver, id: usize) -> std::result::Result<&SegmentSet, Failure> {
    s.segment_sets
        .get(id)
        .ok_or_else(|| Failure::Arg(format!("no segment set {id} (there are {})", s.segment_sets.len())))
}

/// Register `m` fixed points (cell or face centres) evaluated together by
/// `vpm_point_set_update`; `wants` is a sum of VPM_WANT_* bits. Writes its id to `*id`.
#[no_mangle]
pub extern "C" fn vpm_point_set_create(
    solver: *mut VpmSolver,
    m: usize,
    x: *const f64,
    y: *const f64,
    wants: c_int,
    id: *mut usize,
) -> c_int {
    guard("vpm_point_set_create", || {
        let s = arg_mut(solver, "solver")?;
        let id = arg_mut(id, "id")?;
        let w = Wants {
            gradient: wants & VPM_WANT_GRADIENT != 0,
            laplacian: wants & VPM_WANT_LAPLACIAN != 0,
            vorticity: wants & VPM_WANT_VORTICITY != 0,
        };
        s.point_sets.push(PointSet::new(slice(x, m, "x")?.to_vec(), slice(y, m, "y")?.to_vec(), w)?);
        *id = s.point_sets.len() - 1;
        Ok(())
    })
}

/// Evaluate point set `id` at time `time` (s), with ∂û/∂t by the chain rule from the
/// particle rates of the last `vpm_advance` (zero before the first).
#[no_mangle]
pub extern "C" fn vpm_point_set_update(solver: *mut VpmSolver, id: usize, time: f64) -> c_int {
    guard("vpm_point_set_update", || {
        let s = arg_mut(solver, "solver")?;
        point_set(s, id)?;
        let (tol, method) = (s.coupler.config().fmm.tol, s.coupler.config().fmm.method);
        s.point_sets[id].update(s.coupler.particles(), s.coupler.rates(), tol, method, time)?;
        let set = &s.point_sets[id];
        s.counts.add(set.len(), set.wants());
        Ok(())
    })
}

/// û, v̂ (m/s) of point set `id` at its latest level; arrays of the set's length `m`.
#[no_mangle]
pub extern "C" fn vpm_point_set_velocity(
    solver: *const VpmSolver,
    id: usize,
    m: usize,
    u: *mut f64,
    v: *mut f64,
) -> c_int {
    guard("vpm_point_set_velocity", || {
        let set = point_set(arg(solver, "solver")?, id)?;
        if m != set.len() {
            return Err(VpmError::LengthMismatch { what: "point set arrays", got: m, expected: set.len() }.into());
        }
        if set.time().is_none() {
            return Err(Failure::Arg(format!("point set {id} has not been updated yet")));
        }
        let (uh, vh) = set.u_hat();
        slice_mut(u, m, "u")?.copy_from_slice(uh);
        slice_mut(v, m, "v")?.copy_from_slice(vh);
        Ok(())
    })
}

/// ω̂ (1/s) of point set `id` (created with VPM_WANT_VORTICITY).
#[no_mangle]
pub extern "C" fn vpm_point_set_vorticity(solver: *const VpmSolver, id: usize, m: usize, omega: *mut f64) -> c_int {
    guard("vpm_point_set_vorticity", || {
        let set = point_set(arg(solver, "solver")?, id)?;
        if m != set.len() {
            return Err(VpmError::LengthMismatch { what: "point set arrays", got: m, expected: set.len() }.into());
        }
        let w = set.vorticity().ok_or_else(|| {
            Failure::Arg(format!("point set {id} has no vorticity: create it with VPM_WANT_VORTICITY and update it"))
        })?;
        slice_mut(omega, m, "omega")?.copy_from_slice(w);
        Ok(())
    })
}

/// Whether the particles carry an enthalpy dip (1) or not (0): `rust_vpm::dip`.
#[no_mangle]
pub extern "C" fn vpm_has_enthalpy_dip(solver: *const VpmSolver, yes: *mut c_int) -> c_int {
    guard("vpm_has_enthalpy_dip", || {
        *arg_mut(yes, "yes")? = c_int::from(arg(solver, "solver")?.coupler.particles().has_h_dip());
        Ok(())
    })
}

/// The particles' enthalpy dip ĥ (J/kg) at `n` points (x, y) (m).
#[no_mangle]
pub extern "C" fn vpm_enthalpy_dip(
    solver: *const VpmSolver,
    n: usize,
    x: *const f64,
    y: *const f64,
    out: *mut f64,
) -> c_int {
    guard("vpm_enthalpy_dip", || {
        let p = arg(solver, "solver")?.coupler.particles();
        let h = rust_vpm::coupling::dip::enthalpy_dip_at(p, slice(x, n, "x")?, slice(y, n, "y")?)?;
        slice_mut(out, n, "out")?.copy_from_slice(&h);
        Ok(())
    })
}

/// The face value of the particles' enthalpy dip (J/kg) at `n` faces: centre (x, y) (m),
/// unit normal (nx, ny), distance h (m) between the face's two cell centres along the
/// normal (`rust_vpm::dip::face_enthalpy_dip`).
#[no_mangle]
pub extern "C" fn vpm_face_enthalpy_dip(
    solver: *const VpmSolver,
    n: usize,
    x: *const f64,
    y: *const f64,
    nx: *const f64,
    ny: *const f64,
    h: *const f64,
    out: *mut f64,
) -> c_int {
    guard("vpm_face_enthalpy_dip", || {
        let p = arg(solver, "solver")?.coupler.particles();
        let f = rust_vpm::coupling::dip::face_enthalpy_dip(
            p,
            slice(x, n, "x")?,
            slice(y, n, "y")?,
            slice(nx, n, "nx")?,
            slice(ny, n, "ny")?,
            slice(h, n, "h")?,
        )?;
        slice_mut(out, n, "out")?.copy_from_slice(&f);
        Ok(())
    })
}

/// The momentum source f = −s_m(û) + ν∇²û (m/s², Eq. 14) at the points of set `id`
/// (created with gradient and Laplacian, updated after a `vpm_advance`), with ũ (m/s) at
/// the points from the previous level.
#[no_mangle]
pub extern "C" fn vpm_point_set_sources(
    solver: *const VpmSolver,
    id: usize,
    m: usize,
    u_tilde: *const f64,
    v_tilde: *const f64,
    fx: *mut f64,
    fy: *mut f64,
) -> c_int {
    guard("vpm_point_set_sources", || {
        let s = arg(solver, "solver")?;
        let set = point_set(s, id)?;
        Ok(set.momentum_source(
            s.nu,
            slice(u_tilde, m, "u_tilde")?,
            slice(v_tilde, m, "v_tilde")?,
            slice_mut(fx, m, "fx")?,
            slice_mut(fy, m, "fy")?,
        )?)
    })
}

/// Register `n` segments a → b (m), e.g. owner to neighbour cell centre of every face, along
/// which `vpm_segment_set_sources` integrates the momentum source. Writes its id to `*id`.
#[no_mangle]
pub extern "C" fn vpm_segment_set_create(
    solver: *mut VpmSolver,
    n: usize,
    ax: *const f64,
    ay: *const f64,
    bx: *const f64,
    by: *const f64,
    id: *mut usize,
) -> c_int {
    guard("vpm_segment_set_create", || {
        let s = arg_mut(solver, "solver")?;
        let id = arg_mut(id, "id")?;
        let set = SegmentSet::new(
            slice(ax, n, "ax")?.to_vec(),
            slice(ay, n, "ay")?.to_vec(),
            slice(bx, n, "bx")?.to_vec(),
            slice(by, n, "by")?.to_vec(),
            s.laplacian,
        )?;
        s.segment_sets.push(set);
        *id = s.segment_sets.len() - 1;
        Ok(())
    })
}

/// Evaluate segment set `id` at time `time` (s) (see `vpm_point_set_update`).
#[no_mangle]
pub extern "C" fn vpm_segment_set_update(solver: *mut VpmSolver, id: usize, time: f64) -> c_int {
    guard("vpm_segment_set_update", || {
        let s = arg_mut(solver, "solver")?;
        segment_set(s, id)?;
        let (tol, method) = (s.coupler.config().fmm.tol, s.coupler.config().fmm.method);
        s.segment_sets[id].update(s.coupler.particles(), s.coupler.rates(), tol, method, time)?;
        let points = s.segment_sets[id].points();
        s.counts.add(points.len(), points.wants());
        Ok(())
    })
}

/// ∫_a^b f·dl (m²/s²) along every segment of set `id`, f = −s_m(û) + ν∇²û (Eq. 14) by
/// 3-point Gauss, with ũ (m/s) given at both ends from the previous level.
#[no_mangle]
pub extern "C" fn vpm_segment_set_sources(
    solver: *const VpmSolver,
    id: usize,
    n: usize,
    u_tilde_a: *const f64,
    v_tilde_a: *const f64,
    u_tilde_b: *const f64,
    v_tilde_b: *const f64,
    out: *mut f64,
) -> c_int {
    guard("vpm_segment_set_sources", || {
        let s = arg(solver, "solver")?;
        let set = segment_set(s, id)?;
        // ν∇²û only if evaluated (`[sources] laplacian`)
        Ok(set.line_integrals(
            if s.laplacian { s.nu } else { 0.0 },
            [slice(u_tilde_a, n, "u_tilde_a")?, slice(v_tilde_a, n, "v_tilde_a")?],
            [slice(u_tilde_b, n, "u_tilde_b")?, slice(v_tilde_b, n, "v_tilde_b")?],
            slice_mut(out, n, "out")?,
        )?)
    })
}

/// The inviscid acceleration a = −s_m(û)/ρ = −(∂û/∂t + ((ũ + û)·∇)û) (m/s², Eq. 14) at the
/// points of set `id` (created with VPM_WANT_GRADIENT, updated after a `vpm_advance`), with
/// ũ (m/s) at the points. A compressible solver multiplies it by its own ρ (Eq. 14) and uses
/// it in the energy source ũ·s_m(û) (Eq. 15).
#[no_mangle]
pub extern "C" fn vpm_point_set_acceleration(
    solver: *const VpmSolver,
    id: usize,
    m: usize,
    u_tilde: *const f64,
    v_tilde: *const f64,
    ax: *mut f64,
    ay: *mut f64,
) -> c_int {
    guard("vpm_point_set_acceleration", || {
        let set = point_set(arg(solver, "solver")?, id)?;
        Ok(set.momentum_source(
            0.0,
            slice(u_tilde, m, "u_tilde")?,
            slice(v_tilde, m, "v_tilde")?,
            slice_mut(ax, m, "ax")?,
            slice_mut(ay, m, "ay")?,
        )?)
    })
}

/// ∫_a^b a·dl (m²/s²) along every segment of set `id`, a the inviscid acceleration of
/// `vpm_point_set_acceleration`, and, if `laplacian` is not null, ∫_a^b ∇²û·dl (1/s) for
/// the viscous part μ∇²û that a solver with variable viscosity multiplies by its own face μ.
#[no_mangle]
pub extern "C" fn vpm_segment_set_acceleration(
    solver: *const VpmSolver,
    id: usize,
    n: usize,
    u_tilde_a: *const f64,
    v_tilde_a: *const f64,
    u_tilde_b: *const f64,
    v_tilde_b: *const f64,
    out: *mut f64,
    laplacian: *mut f64,
) -> c_int {
    guard("vpm_segment_set_acceleration", || {
        let set = segment_set(arg(solver, "solver")?, id)?;
        set.line_integrals(
            0.0,
            [slice(u_tilde_a, n, "u_tilde_a")?, slice(v_tilde_a, n, "v_tilde_a")?],
            [slice(u_tilde_b, n, "u_tilde_b")?, slice(v_tilde_b, n, "v_tilde_b")?],
            slice_mut(out, n, "out")?,
        )?;
        if !laplacian.is_null() {
            set.laplacian_integrals(slice_mut(laplacian, n, "laplacian")?)?;
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::ptr::{null, null_mut};

    fn last() -> String {
        // SAFETY: vpm_last_error returns a valid C string.
        unsafe { CStr::from_ptr(vpm_last_error()) }.to_string_lossy().into_owned()
    }

    fn solver_from(text: &str) -> (*mut VpmSolver, tempfile::TempDir) {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("vpmProperties.toml");
        std::fs::write(&path, text).unwrap();
        let c = CString::new(path.to_str().unwrap()).unwrap();
        let mut h = null_mut();
        assert_eq!(vpm_create(c.as_ptr(), 1e-4, 1.0, &mut h), VPM_OK, "{}", last());
        (h, dir)
    }

    const VORTEX: &str = "[particles]\nspacing = 0.02\n[free_stream]\nu = 1.0\n[[vortex]]\nkind = \"lamb-oseen\"\n\
                          x = 0.0\ny = 0.0\ngamma = 0.5\ncore_radius = 0.1\n";

    #[test]
    fn errors_name_the_call_and_the_cause() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("bad.toml");
        std::fs::write(&path, "[particles]\nspacing = -1\n").unwrap();
        let c = CString::new(path.to_str().unwrap()).unwrap();
        let mut h = null_mut();
        assert_eq!(vpm_create(c.as_ptr(), 1e-4, 1.0, &mut h), VPM_ERROR);
        assert!(h.is_null());
        let e = last();
        assert!(e.starts_with("vpm_create: ") && e.contains("bad.toml:2:11") && e.contains("spacing"), "{e}");
        assert_eq!(vpm_create(null(), 1e-4, 1.0, &mut h), VPM_ERROR);
        assert!(last().contains("`path` is null"));
        let mut n = 0;
        assert_eq!(vpm_particle_count(null(), &mut n), VPM_ERROR);
        assert!(last().contains("`solver` is null"));
    }

    #[test]
    fn nan_input_is_an_error_not_a_panic() {
        let (h, _dir) = solver_from(VORTEX);
        let x = [0.1, f64::NAN];
        let y = [0.0, 0.0];
        let (mut u, mut v) = ([0.0; 2], [0.0; 2]);
        let rc = vpm_induce(
            h,
            2,
            x.as_ptr(),
            y.as_ptr(),
            u.as_mut_ptr(),
            v.as_mut_ptr(),
            null_mut(),
            null_mut(),
            null_mut(),
            null_mut(),
        );
        assert_eq!(rc, VPM_ERROR);
        assert!(last().contains("target 1"), "{}", last());
        let g = [f64::INFINITY];
        let s = [0.01];
        assert_eq!(vpm_add_particles(h, 1, x.as_ptr(), y.as_ptr(), g.as_ptr(), s.as_ptr()), VPM_ERROR);
        assert!(last().contains("gamma"), "{}", last());
        vpm_destroy(h);
    }

    unsafe extern "C" fn uniform_inside_x_below_half(
        _ctx: *mut c_void,
        n: usize,
        x: *const f64,
        _y: *const f64,
        u: *mut f64,
        v: *mut f64,
        inside: *mut c_uchar,
    ) -> c_int {
        for k in 0..n {
            *u.add(k) = 1.0;
            *v.add(k) = 0.0;
            *inside.add(k) = u8::from(*x.add(k) < 0.5);
        }
        0
    }

    /// Particles carried past the "mesh" edge x = 0.5 by ũ = (1, 0) are removed and counted
    /// (remeshing off, so that the count is the seeded one minus the removed).
    #[test]
    fn advance_moves_with_the_sampled_velocity_and_removes_leavers() {
        let (h, _dir) = solver_from(&format!("{VORTEX}[remesh]\nrotation = 0\n"));
        let mut n0 = 0;
        vpm_particle_count(h, &mut n0);
        for k in 0..20 {
            assert_eq!(
                vpm_advance(h, 0.02 * k as f64, 0.02, Some(uniform_inside_x_below_half), null_mut()),
                VPM_OK,
                "{}",
                last()
            );
        }
        let (mut n, mut gone) = (0, 0);
        vpm_particle_count(h, &mut n);
        vpm_removed_count(h, &mut gone);
        assert!(gone > 0 && n + gone == n0, "{n} + {gone} != {n0}");
        let mut x = vec![0.0; n];
        let mut rest = vec![0.0; 3 * n];
        let (a, b) = rest.split_at_mut(n);
        let (b, c) = b.split_at_mut(n);
        assert_eq!(vpm_get_particles(h, n, x.as_mut_ptr(), a.as_mut_ptr(), b.as_mut_ptr(), c.as_mut_ptr()), VPM_OK);
        assert!(x.iter().all(|&x| x < 0.5));
        vpm_destroy(h);
    }

    /// The segment-set line integral through the C ABI equals the library's.
    #[test]
    fn segment_sources_through_the_abi() {
        let (h, _dir) = solver_from(VORTEX);
        let (ax, ay, bx, by) = ([0.05, -0.1], [0.0, 0.05], [0.15, 0.1], [0.02, 0.05]);
        let mut id = usize::MAX;
        assert_eq!(vpm_segment_set_create(h, 2, ax.as_ptr(), ay.as_ptr(), bx.as_ptr(), by.as_ptr(), &mut id), VPM_OK);
        assert_eq!(vpm_segment_set_update(h, id, 0.0), VPM_OK, "{}", last());
        let z = [0.0; 2];
        let mut out = [0.0; 2];
        let rc = vpm_segment_set_sources(h, id, 2, z.as_ptr(), z.as_ptr(), z.as_ptr(), z.as_ptr(), out.as_mut_ptr());
        assert_eq!(rc, VPM_ERROR, "no rates before the first advance");
        assert!(last().contains("rates"), "{}", last());
        assert_eq!(vpm_advance(h, 0.0, 0.01, Some(uniform_inside_x_below_half), null_mut()), VPM_OK, "{}", last());
        assert_eq!(vpm_segment_set_update(h, id, 0.01), VPM_OK, "{}", last());
        let rc = vpm_segment_set_sources(h, id, 2, z.as_ptr(), z.as_ptr(), z.as_ptr(), z.as_ptr(), out.as_mut_ptr());
        assert_eq!(rc, VPM_OK, "{}", last());
        // SAFETY: h is live.
        let s = unsafe { &*h };
        let mut expect = [0.0; 2];
        s.segment_sets[id].line_integrals(1e-4, [&z, &z], [&z, &z], &mut expect).unwrap();
        assert_eq!(out, expect);
        assert!(out[0] > 0.0, "outward radial segment: pressure rises outward");
        assert_eq!(vpm_segment_set_update(h, 7, 0.0), VPM_ERROR);
        assert!(last().contains("no segment set 7"));
        vpm_destroy(h);
    }

    /// The seeding calls: a line across a Lamb–Oseen core on a 0.02 grid seeds the particles
    /// whose |ω̃| passes the threshold, joins them to the solver and counts them; a solver
    /// without `[seeding]` and a line off the mesh are errors naming the cause.
    #[test]
    fn seeding_through_the_c_abi() {
        let (none, _d0) = solver_from(VORTEX);
        let mut yes = 1;
        assert_eq!(vpm_has_seeding(none, &mut yes), VPM_OK);
        assert_eq!(yes, 0);
        let (mut cx, mut cy) = (Vec::new(), Vec::new());
        for j in 0..50 {
            for i in 0..50 {
                cx.push(-0.5 + 0.02 * (i as f64 + 0.5));
                cy.push(-0.5 + 0.02 * (j as f64 + 0.5));
            }
        }
        let size = vec![0.02; cx.len()];
        let mut band = 0;
        let rc = vpm_seeding_create(none, cx.len(), cx.as_ptr(), cy.as_ptr(), size.as_ptr(), &mut band);
        assert_eq!(rc, VPM_ERROR);
        assert!(last().contains("no [seeding]"), "{}", last());
        vpm_destroy(none);

        let text = "[particles]\nspacing = 0.02\noverlap = 0.5\n[seeding]\nline = [[0.0, -0.4], [0.0, 0.4]]\n\
                    relative_threshold = 0.01\nu_ref = 1.0\n";
        let (h, _d1) = solver_from(text);
        assert_eq!(vpm_has_seeding(h, &mut yes), VPM_OK);
        assert_eq!(yes, 1);
        assert_eq!(
            vpm_seeding_create(h, cx.len(), cx.as_ptr(), cy.as_ptr(), size.as_ptr(), &mut band),
            VPM_OK,
            "{}",
            last()
        );
        let mut cells = vec![0usize; band];
        assert_eq!(vpm_seeding_band(h, band, cells.as_mut_ptr()), VPM_OK);
        let omega: Vec<f64> = cells.iter().map(|&i| 15.9 * (-(cx[i] * cx[i] + cy[i] * cy[i]) / 0.01).exp()).collect();
        let mut seeded = 0;
        // dt must make h = u_ref dt
        assert_eq!(vpm_seed(h, 0.01, band, omega.as_ptr(), &mut seeded), VPM_ERROR);
        assert!(last().contains("Eq. 26"), "{}", last());
        assert_eq!(vpm_seed(h, 0.02, band, omega.as_ptr(), &mut seeded), VPM_OK, "{}", last());
        // |ω| ≥ 1% of the peak: r ≤ r_c √ln 100 = 0.215, 21 or 22 points, plus 2 × 2 margin
        assert!((20..=28).contains(&seeded), "{seeded} seeded");
        let mut n = 0;
        assert_eq!(vpm_particle_count(h, &mut n), VPM_OK);
        assert_eq!(n, seeded);
        let (mut a, mut l, mut t, mut g) = (0, 0, 0, 0.0);
        assert_eq!(vpm_seeding_counts(h, &mut a, &mut l, &mut t, &mut g), VPM_OK);
        assert_eq!((a, l, t), (1, seeded, seeded));
        assert!(g > 0.0);
        let mut due = 0;
        assert_eq!(vpm_seeding_due(h, 3, &mut due), VPM_OK);
        assert_eq!(due, 1);
        vpm_destroy(h);

        let off = "[particles]\nspacing = 0.02\n[seeding]\nline = [[0.0, 0.3], [0.0, 0.9]]\n";
        let (h, _d2) = solver_from(off);
        assert_eq!(vpm_seeding_create(h, cx.len(), cx.as_ptr(), cy.as_ptr(), size.as_ptr(), &mut band), VPM_ERROR);
        assert!(last().contains("outside the mesh"), "{}", last());
        vpm_destroy(h);
    }
}
