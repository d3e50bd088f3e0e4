/* C ABI of rust-vpm for the OpenFOAM split-velocity solvers (openfoam-bridge/src/lib.rs).
 *
 * Every call returns VPM_OK (0) or an error status and, on error, leaves a message naming
 * what and where, read with vpm_last_error() (valid until the next failing call on the same
 * thread). No Rust panic crosses this boundary: it becomes VPM_PANIC.
 * Arrays are caller-owned doubles of the stated length. SI units; 2D (x, y).
 * Equations: Huntley, Jones & Gaitonde, J. Aircraft 2019.
 */
#ifndef VPM_BRIDGE_H
#define VPM_BRIDGE_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define VPM_OK 0
#define VPM_ERROR 1
#define VPM_PANIC 2

/* Bits of `wants` in vpm_point_set_create. */
#define VPM_WANT_GRADIENT 1
#define VPM_WANT_LAPLACIAN 2
#define VPM_WANT_VORTICITY 4

typedef struct VpmSolver VpmSolver;

/* The CFD's remaining velocity u~ at n points: fill u, v (m/s) and inside (1 in the mesh,
 * 0 outside). Return 0 on success. */
typedef int (*vpm_sampler)(void* ctx, size_t n, const double* x, const double* y,
                           double* u, double* v, unsigned char* inside);

const char* vpm_last_error(void);

/* A solver from a coupling file (constant/vpmProperties.toml), the CFD's laminar viscosity
 * nu (m2/s) and the run's duration (s, widens the seeding radius for viscous spreading). */
int vpm_create(const char* path, double nu, double duration, VpmSolver** out);
void vpm_destroy(VpmSolver* solver);
/* One line naming the active components, NUL-terminated into buf[len]. */
int vpm_describe(const VpmSolver* solver, char* buf, size_t len);
/* The active components alone (FMM tolerance, diffusion, remeshing, free stream). */
int vpm_components(const VpmSolver* solver, char* buf, size_t len);

/* Whether a component is on: "laplacian", "energy", "particle_output", "seeding". */
int vpm_wants(const VpmSolver* solver, const char* what, int* yes);
/* Points evaluated since the start, by kind (u^, grad u^, Lap u^, omega^), one line. */
int vpm_counters(const VpmSolver* solver, char* buf, size_t len);

int vpm_particle_count(const VpmSolver* solver, size_t* n);
int vpm_removed_count(const VpmSolver* solver, size_t* n);
int vpm_remesh_count(const VpmSolver* solver, size_t* n);
/* Total circulation of the particles, sum of gamma (m^2/s). */
int vpm_circulation(const VpmSolver* solver, double* gamma);
/* Seeding from the mesh vorticity (a [seeding] table; docs/coupling.md, "Seeding"):
 * create with all cell centres and sizes (m) -> the band of cells each seeding reads;
 * vpm_seed takes omega~ (1/s) at the band's cells, adds the new particles and returns
 * their number; the caller then transfers their velocity and flux from u~ and phi~. */
int vpm_has_seeding(const VpmSolver* solver, int* yes);
int vpm_seeding_create(VpmSolver* solver, size_t n, const double* x, const double* y,
                       const double* size, size_t* band);
int vpm_seeding_band(const VpmSolver* solver, size_t n, size_t* cells);
int vpm_seeding_due(const VpmSolver* solver, size_t step, int* yes);
/* The vortex peak |omega~| (1/s) the relative threshold refers to (the mesh's at the start). */
int vpm_seeding_reference(VpmSolver* solver, double peak);
int vpm_seed(VpmSolver* solver, double dt, size_t n, const double* omega, size_t* seeded);
int vpm_seeding_counts(const VpmSolver* solver, size_t* attempts, size_t* last,
                       size_t* total, double* gamma);
int vpm_get_particles(const VpmSolver* solver, size_t n,
                      double* x, double* y, double* gamma, double* sigma);
int vpm_add_particles(VpmSolver* solver, size_t n, const double* x, const double* y,
                      const double* gamma, const double* sigma);
/* CSV x,y,gamma,sigma, written atomically; read replaces all particles (restart). */
int vpm_write_particles(const VpmSolver* solver, const char* path);
/* Restart state (remeshing clock, counters, the seeder's peak), TOML, written atomically. */
int vpm_write_state(const VpmSolver* solver, const char* path);
int vpm_read_state(VpmSolver* solver, const char* path);
int vpm_read_particles(VpmSolver* solver, const char* path);

/* RK4 (Eq. 7) with PSE (Eq. 8) from t to t + dt, particles moving with u^_p plus u~ from
 * the sampler (the free stream of the config where a stage point is outside the mesh);
 * M4' remeshing when due; then particles the sampler finds outside are removed, and the
 * particle rates (for du^/dt) are taken at the new state. On error nothing changes. */
int vpm_advance(VpmSolver* solver, double t, double dt, vpm_sampler sampler, void* ctx);

/* u^ (Eq. 9) at m points; where not NULL: grad[4k..4k+3] = du/dx, du/dy, dv/dx, dv/dy
 * (Eq. 25), omega^ (Eqs. 4-6), Laplacian of u^. */
int vpm_induce(const VpmSolver* solver, size_t m, const double* x, const double* y,
               double* u, double* v, double* grad, double* omega, double* lap_x, double* lap_y);

/* Fixed points (cell/face centres) evaluated together. du^/dt, for the source, follows by
 * the chain rule (Eqs. 20-22) from the particle rates of the last vpm_advance. */
int vpm_point_set_create(VpmSolver* solver, size_t m, const double* x, const double* y,
                         int wants, size_t* id);
int vpm_point_set_update(VpmSolver* solver, size_t id, double time);
int vpm_point_set_velocity(const VpmSolver* solver, size_t id, size_t m, double* u, double* v);
int vpm_point_set_vorticity(const VpmSolver* solver, size_t id, size_t m, double* omega);
/* The core's enthalpy dip carried by the particles (rust_vpm::dip; docs/coupling.md,
 * "The core's thermodynamic dip"): whether they carry one; h^ (J/kg) at n points; and the
 * face value of h^ at n faces (centre x, y; unit normal nx, ny; distance h between the
 * face's cell centres along the normal, m) that makes the finite-volume flux difference
 * the point derivative of h^ at the cell centres. Zero without a dip. */
int vpm_has_enthalpy_dip(const VpmSolver* solver, int* yes);
int vpm_enthalpy_dip(const VpmSolver* solver, size_t n, const double* x, const double* y, double* out);
int vpm_face_enthalpy_dip(const VpmSolver* solver, size_t n, const double* x, const double* y,
                          const double* nx, const double* ny, const double* h, double* out);
/* f = -s_m(u^) + nu Lap(u^) (Eq. 14, per unit mass) with u~ at the points (previous level);
 * needs a set with VPM_WANT_GRADIENT | VPM_WANT_LAPLACIAN updated after a vpm_advance. */
int vpm_point_set_sources(const VpmSolver* solver, size_t id, size_t m,
                          const double* u_tilde, const double* v_tilde, double* fx, double* fy);

/* Segments a -> b (owner to neighbour cell centre of each face) along which f is
 * integrated by 3-point Gauss: out[k] = integral of f . dl (m2/s2), u~ given at both ends. */
int vpm_segment_set_create(VpmSolver* solver, size_t n, const double* ax, const double* ay,
                           const double* bx, const double* by, size_t* id);
int vpm_segment_set_update(VpmSolver* solver, size_t id, double time);
int vpm_segment_set_sources(const VpmSolver* solver, size_t id, size_t n,
                            const double* u_tilde_a, const double* v_tilde_a,
                            const double* u_tilde_b, const double* v_tilde_b, double* out);

/* Compressible and variable-viscosity solvers. The inviscid acceleration
 * a = -s_m(u^)/rho = -(du^/dt + ((u~ + u^).grad) u^) (m/s2, Eq. 14) at the points of a set
 * made with VPM_WANT_GRADIENT; and along segments, out[k] = integral of a . dl (m2/s2) and,
 * if laplacian is not NULL, laplacian[k] = integral of Lap(u^) . dl (1/s), which the solver
 * multiplies by its own face viscosity mu_eff. */
int vpm_point_set_acceleration(const VpmSolver* solver, size_t id, size_t m,
                               const double* u_tilde, const double* v_tilde,
                               double* ax, double* ay);
int vpm_segment_set_acceleration(const VpmSolver* solver, size_t id, size_t n,
                                 const double* u_tilde_a, const double* v_tilde_a,
                                 const double* u_tilde_b, const double* v_tilde_b,
                                 double* out, double* laplacian);

#ifdef __cplusplus
}
#endif

#endif
