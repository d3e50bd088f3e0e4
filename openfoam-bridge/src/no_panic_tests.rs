//! No panic behind the C++ boundary (issue 22, part 4): every entry of [`crate::bridge`] that
//! takes slices, indices or paths, fed random lengths (mismatched ones included), NaN, ±inf,
//! huge and tiny coordinates, out-of-range set ids and garbage files, returns `Ok` or an
//! `Err` naming the call, and no `Err` is a panic caught by [`crate::error::guard`]
//! ([`Failure::Panic`], shown as "internal error (please report)"): the guard keeps a panic
//! from unwinding into C++, these properties check that there is none to catch.
//!
//! The entries: `create`, `point_set_create/update/velocity/acceleration`,
//! `segment_set_create/update/sources/acceleration/laplacian`, `vorticity_at`,
//! `enthalpy_dip`, `face_enthalpy_dip`, `seeding_create/reference/due`, `seed`,
//! `seeding_counts`, `read_particles`, `write_particles`, `read_state`, `write_state`,
//! `circulation` and `advance` (with a Rust [`Sampler`] that returns NaN, huge or no
//! velocities, random inside flags, or fails), each followed by the calls that use what it
//! left (a restart's particles and state are advanced, evaluated and seeded), and the calls
//! without a guard (`describe`, `particle_extent`, ...) on what `create` and
//! `read_particles` made.
//!
//! Case counts: 256 cases per property ([`CASES`]; the environment's `PROPTEST_CASES`
//! overrides it), 9 properties, 2,304 cases in all, plus one plain test that the valid
//! examples are valid. The seed is fixed (`PROPTEST_RNG_SEED` sets another); no regression
//! files are written. About 3 s in release on two cores.
//!
//! The problems these properties found, now errors that name the input, each kept as a
//! test `known_*` below (the generators still leave those inputs out): a seeding line of
//! huge length (`seeding_create` panicked allocating its points), a large ω̃ or |Γ| followed
//! by `advance` (more than a turn per particle step: the particles scattered and each remesh
//! multiplied them until memory ran out), a particle beyond 2^52 lattice spacings at a
//! remesh (an index overflow), a face spacing below 1e-6 of the particles' extent in
//! `face_enthalpy_dip` (an overflow, and O(span/h) work), and a restart state with
//! `seeding_first_last` > `seeding_attempts` (a subtraction overflow). Face spacings between
//! 0 and 1e-3 m are left out of the generators (the cost grows as 1/h).

use crate::bridge::Sampler;
use crate::error::{Error, Failure};
use crate::solver::Solver;
use crate::testing::solver_from;
use cxx::let_cxx_string;
use proptest::prelude::*;
use proptest::sample::Index;
use proptest::test_runner::RngSeed;
use rust_vpm::Particles;
use std::path::Path;
use std::sync::OnceLock;

/// Cases per property.
const CASES: u32 = 256;

/// How [`crate::error::guard`] shows a caught panic.
const PANIC_TEXT: &str = "internal error (please report)";

fn config() -> ProptestConfig {
    let cases = std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(CASES);
    let mut c = ProptestConfig::with_cases(cases);
    c.failure_persistence = None;
    if std::env::var_os("PROPTEST_RNG_SEED").is_none() {
        c.rng_seed = RngSeed::Fixed(0x22_04);
    }
    c
}

/// A Lamb–Oseen vortex (Γ = 0.5, r_c = 0.1) of about 270 particles (spacing 0.04), in a
/// free stream, remeshed every radian: small, so that a case costs milliseconds.
const VORTEX: &str = "[particles]\nspacing = 0.04\n[free_stream]\nu = 1.0\n[[vortex]]\nkind = \"lamb-oseen\"\n\
                      x = 0.0\ny = 0.0\ngamma = 0.5\ncore_radius = 0.1\n";

/// No particles, a seeding line across the mesh of [`grid`].
const SEEDING: &str = "[particles]\nspacing = 0.02\noverlap = 0.5\n[free_stream]\nu = 1.0\n[seeding]\n\
                       line = [[0.0, -0.4], [0.0, 0.4]]\nrelative_threshold = 0.01\nu_ref = 1.0\n";

/// The tables of a coupling file that the other examples leave out, with their values.
const SEEDING_TABLES: &str = "[fmm]\ntol = 1e-4\nmethod = \"direct\"\n[diffusion]\nenabled = false\n[remesh]\n\
                              rotation = 0.5\ndrop_below = 1e-3\n[sources]\nlaplacian = \"on\"\nenergy = \"off\"\n\
                              [output]\nparticles = false\n[initial]\nvortex = \"in-u\"\n[substeps]\n\
                              max_rotation = 0.25\nmax_count = 8\n[seeding]\nline = [[0.3, -0.4], [0.3, 0.4]]\n\
                              every = 2\nabsolute_threshold = 0.5\nmargin = 1\nneighbours = 4\n\
                              overlap_correction = true\n";

/// [`SEEDING`] with a second line.
const SEEDING2: &str = "[particles]\nspacing = 0.02\noverlap = 0.5\n[free_stream]\nu = 1.0\n[seeding]\n\
                        line = [[0.0, -0.4], [0.0, 0.4]]\nsecond_line = [[0.06, -0.4], [0.06, 0.4]]\n";

/// `r`, if an error, names `call` and is no caught panic.
fn no_panic<T>(call: &str, r: &Result<T, Error>) -> Result<(), TestCaseError> {
    if let Err(e) = r {
        let shown = e.to_string();
        prop_assert!(
            !matches!(e.failure, Failure::Panic(_)) && !shown.contains(PANIC_TEXT),
            "{} panicked: {}",
            call,
            shown
        );
        prop_assert_eq!(e.call, call);
        prop_assert!(shown.starts_with(&format!("{call}: ")), "{}", shown);
    }
    Ok(())
}

/// The calls without a guard (a panic there would unwind into C++): all of them.
fn plain_calls(s: &Solver) {
    let _ = (s.wants_laplacian(), s.wants_energy(), s.wants_particle_output(), s.has_seeding());
    let _ = (s.initial_vortex(), s.describe(), s.components(), s.counters());
    let _ = (s.particle_count(), s.removed_count(), s.remesh_count(), s.substeps(), s.particle_extent());
    let _ = s.has_enthalpy_dip();
}

// ---------------------------------------------------------------------------------------
// Generators.

/// A coordinate: mostly near the vortex, sometimes far, non-finite or extreme.
fn coord() -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => -0.6..0.6f64,
        2 => -1e3..1e3f64,
        1 => prop::sample::select(
            &[
                f64::NAN,
                -f64::NAN,
                f64::INFINITY,
                f64::NEG_INFINITY,
                0.0,
                -0.0,
                5e-324,
                -5e-324,
                1e-300,
                1e300,
                -1e300,
                f64::MAX,
                f64::MIN,
                1e17,
            ][..]
        ),
    ]
}

/// A length: mostly `n`, sometimes another (the mismatched lengths).
fn len_near(n: usize) -> BoxedStrategy<usize> {
    prop_oneof![6 => Just(n), 1 => Just(0), 2 => 0..n + 3].boxed()
}

/// `k` input slices of lengths near a common one (0 to 24).
fn slices(k: usize) -> impl Strategy<Value = Vec<Vec<f64>>> {
    (0..24usize).prop_flat_map(move |n| {
        let one = len_near(n).prop_flat_map(|m| prop::collection::vec(coord(), m)).boxed();
        vec![one; k]
    })
}

/// A set id: the one just made, one past it, or anything.
#[derive(Debug, Clone, Copy)]
enum Id {
    Made,
    After(usize),
    Any(usize),
}

fn id() -> impl Strategy<Value = Id> {
    prop_oneof![6 => Just(Id::Made), 1 => (1..4usize).prop_map(Id::After), 1 => any::<usize>().prop_map(Id::Any)]
}

impl Id {
    fn of(self, made: Option<usize>) -> usize {
        let made = made.unwrap_or(0);
        match self {
            Id::Made => made,
            Id::After(k) => made.saturating_add(k),
            Id::Any(v) => v,
        }
    }
}

/// A face spacing (m): ordinary, zero, negative, non-finite, huge (tiny ones: see
/// `known_face_dip_of_a_tiny_h`).
fn spacing() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => 1e-3..0.2f64,
        1 => prop::sample::select(&[0.0, -0.0, -0.02, f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1e300][..]),
    ]
}

/// A time (s).
fn time() -> impl Strategy<Value = f64> {
    prop_oneof![4 => 0.0..1.0f64, 1 => coord()]
}

/// A CFD step (s): ordinary ones, and zero, negative, non-finite, beyond PSE's limit, tiny.
/// (Huge velocities times dt stay below 1e17 m: see `known_remesh_of_a_far_particle`.)
fn step() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => 1e-4..0.05f64,
        1 => prop::sample::select(
            &[0.0, -0.0, -0.01, f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1e300, 5e-324, 100.0, 0.5][..]
        ),
    ]
}

/// A velocity the sampler returns.
fn velocity() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -2.0..2.0f64,
        1 => prop::sample::select(&[f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 0.0, 1e10, -1e10, 5e-324][..]),
    ]
}

/// A mesh sampler with random manners.
#[derive(Debug, Clone)]
struct Fuzzy {
    u: f64,
    v: f64,
    /// `inside` flag for point k: 0 (outside), 1, or another non-zero byte.
    inside: Inside,
    /// Leave `u`, `v` as given (whatever the caller put there).
    silent: bool,
    /// Fail at this call (0, 1, …), if any.
    fail_at: Option<usize>,
    calls: usize,
}

#[derive(Debug, Clone, Copy)]
enum Inside {
    All,
    None,
    Alternate,
    Byte(u8),
    Below(f64),
}

impl Sampler for Fuzzy {
    fn sample(&mut self, x: &[f64], _y: &[f64], u: &mut [f64], v: &mut [f64], inside: &mut [u8]) -> Result<(), String> {
        let call = self.calls;
        self.calls += 1;
        if self.fail_at == Some(call) {
            return Err("the mesh velocity sampler failed: fuzz".into());
        }
        if !self.silent {
            u.fill(self.u);
            v.fill(self.v);
        }
        for (k, f) in inside.iter_mut().enumerate() {
            *f = match self.inside {
                Inside::All => 1,
                Inside::None => 0,
                Inside::Alternate => (k % 2) as u8,
                Inside::Byte(b) => b,
                Inside::Below(edge) => u8::from(x[k] < edge),
            };
        }
        Ok(())
    }
}

fn sampler() -> impl Strategy<Value = Fuzzy> {
    let inside = prop_oneof![
        4 => Just(Inside::All),
        1 => Just(Inside::None),
        1 => Just(Inside::Alternate),
        1 => any::<u8>().prop_map(Inside::Byte),
        2 => coord().prop_map(Inside::Below),
    ];
    (velocity(), velocity(), inside, prop::bool::weighted(0.1), prop::option::weighted(0.15, 0..12usize))
        .prop_map(|(u, v, inside, silent, fail_at)| Fuzzy { u, v, inside, silent, fail_at, calls: 0 })
}

/// ũ = 0 everywhere, all points inside.
fn still() -> Fuzzy {
    Fuzzy { u: 0.0, v: 0.0, inside: Inside::All, silent: false, fail_at: None, calls: 0 }
}

/// A solver of [`VORTEX`], advanced once (so that it has particle rates) if `advanced`.
/// Made as `create` makes it, except that the particles with their enthalpy dip, whose
/// quadrature takes most of the 20 ms of a compressible `create`, are made once and copied.
fn vortex(advanced: bool) -> (Solver, tempfile::TempDir) {
    static PARTICLES: OnceLock<Particles> = OnceLock::new();
    let particles = PARTICLES.get_or_init(|| solver_from(VORTEX).0.coupler.particles().clone());
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("vpmProperties.toml");
    std::fs::write(&path, VORTEX).unwrap();
    let mut s = Solver::new(&path, 1e-4, 1.0, false).unwrap_or_else(|e| panic!("{e}"));
    s.coupler.set_particles(particles.clone()).unwrap_or_else(|e| panic!("{e}"));
    if advanced {
        s.advance_with(0.0, 0.01, still()).unwrap_or_else(|e| panic!("{e}"));
    }
    (s, dir)
}

/// Cell centres and sizes of a 40 x 40 grid of 0.025 on [-0.5, 0.5]².
fn grid() -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let (mut cx, mut cy) = (Vec::new(), Vec::new());
    for j in 0..40 {
        for i in 0..40 {
            cx.push(-0.5 + 0.025 * (i as f64 + 0.5));
            cy.push(-0.5 + 0.025 * (j as f64 + 0.5));
        }
    }
    let size = vec![0.025; cx.len()];
    (cx, cy, size)
}

/// Mesh cells for `seeding_create`: the grid, with some entries spoiled, or random slices.
fn cells() -> impl Strategy<Value = (Vec<f64>, Vec<f64>, Vec<f64>)> {
    let (cx, cy, size) = grid();
    let n = cx.len();
    let spoiled = prop::collection::vec((0..3usize, 0..n, coord()), 0..4).prop_map(move |changes| {
        let mut c = [cx.clone(), cy.clone(), size.clone()];
        for (which, at, value) in changes {
            c[which][at] = value;
        }
        let [a, b, s] = c;
        (a, b, s)
    });
    let random = slices(3).prop_map(|mut v| {
        let s = v.pop().unwrap_or_default();
        let y = v.pop().unwrap_or_default();
        let x = v.pop().unwrap_or_default();
        (x, y, s)
    });
    prop_oneof![3 => spoiled, 1 => random]
}

/// One change to a file's bytes.
#[derive(Debug, Clone)]
enum Mutation {
    Truncate(Index),
    ReplaceByte(Index, u8),
    DuplicateLine(Index),
    DeleteLine(Index),
    ReplaceNumber(Index, &'static str),
}

const ODD_NUMBERS: &[&str] = &[
    "nan",
    "inf",
    "-inf",
    "1e400",
    "-0",
    "0",
    "5e-324",
    "1e300",
    "-1e300",
    "1e16",
    "9223372036854775807",
    "4294967295",
    "18446744073709551616",
    "x",
    "",
];

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        1 => any::<Index>().prop_map(Mutation::Truncate),
        1 => (any::<Index>(), any::<u8>()).prop_map(|(i, b)| Mutation::ReplaceByte(i, b)),
        1 => any::<Index>().prop_map(Mutation::DuplicateLine),
        1 => any::<Index>().prop_map(Mutation::DeleteLine),
        3 => (any::<Index>(), prop::sample::select(ODD_NUMBERS)).prop_map(|(i, s)| Mutation::ReplaceNumber(i, s)),
    ]
}

/// Byte ranges of the lines (with their '\n') or of the numbers of `b`.
fn ranges(b: &[u8], numbers: bool) -> Vec<std::ops::Range<usize>> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let start = i;
        if numbers {
            if !(b[i].is_ascii_digit() && (i == 0 || !b[i - 1].is_ascii_alphanumeric() && b[i - 1] != b'_')) {
                i += 1;
                continue;
            }
            while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'.' || b[i] == b'-' || b[i] == b'+') {
                i += 1;
            }
        } else {
            while i < b.len() && b[i] != b'\n' {
                i += 1;
            }
            i = (i + 1).min(b.len());
        }
        out.push(start..i);
    }
    out
}

fn apply(b: &mut Vec<u8>, m: &Mutation) {
    match m {
        Mutation::Truncate(at) => b.truncate(at.index(b.len() + 1)),
        Mutation::ReplaceByte(at, v) => {
            if !b.is_empty() {
                let i = at.index(b.len());
                b[i] = *v;
            }
        }
        Mutation::DuplicateLine(at) | Mutation::DeleteLine(at) => {
            let lines = ranges(b, false);
            if !lines.is_empty() {
                let r = lines[at.index(lines.len())].clone();
                if matches!(m, Mutation::DeleteLine(_)) {
                    b.drain(r);
                } else {
                    let line = b[r.clone()].to_vec();
                    b.splice(r.start..r.start, line);
                }
            }
        }
        Mutation::ReplaceNumber(at, with) => {
            let numbers = ranges(b, true);
            if !numbers.is_empty() {
                b.splice(numbers[at.index(numbers.len())].clone(), with.bytes());
            }
        }
    }
}

/// Random bytes, or one of `valid` with one to four mutations (without the random byte
/// replacements unless `bytewise`).
fn garbage(valid: Vec<Vec<u8>>, bytewise: bool) -> impl Strategy<Value = Vec<u8>> {
    let mutation =
        mutation().prop_filter("no random byte", move |m| bytewise || !matches!(m, Mutation::ReplaceByte(..)));
    prop_oneof![
        1 => prop::collection::vec(any::<u8>(), 0..300),
        3 => (prop::sample::select(valid), prop::collection::vec(mutation, 1..5)).prop_map(|(mut b, ms)| {
            for m in &ms {
                apply(&mut b, m);
            }
            b
        }),
    ]
}

/// Where a garbage file is put: a name (its extension picks the reader), or a path that is
/// no file (missing, a directory, empty, not UTF-8, with a NUL).
#[derive(Debug, Clone)]
enum Place {
    File(&'static str),
    Missing,
    Directory,
    Empty,
    NotUtf8,
    Nul,
}

fn place(names: &'static [&'static str]) -> impl Strategy<Value = Place> {
    prop_oneof![
        12 => prop::sample::select(names).prop_map(Place::File),
        1 => Just(Place::Missing),
        1 => Just(Place::Directory),
        1 => Just(Place::Empty),
        1 => Just(Place::NotUtf8),
        1 => Just(Place::Nul),
    ]
}

/// The bytes of the path `place` in `dir`, with `bytes` written there if it is a file.
fn put(dir: &Path, place: &Place, bytes: &[u8]) -> Vec<u8> {
    let at = |name: &str| dir.join(name).to_str().expect("a UTF-8 temporary directory").as_bytes().to_vec();
    match place {
        Place::File(name) => {
            std::fs::write(dir.join(name), bytes).expect("write the case");
            at(name)
        }
        Place::Missing => at("none/such.csv"),
        Place::Directory => at(""),
        Place::Empty => Vec::new(),
        Place::NotUtf8 => {
            let mut p = at("p");
            p.extend(b"\xff\xfe.csv");
            p
        }
        Place::Nul => {
            let mut p = at("p");
            p.extend(b"\0.csv");
            p
        }
    }
}

/// A particle file as `write_particles` writes it (with h_dip), and a .npy one.
fn particle_files() -> Vec<Vec<u8>> {
    let (s, dir) = vortex(false);
    let path = dir.path().join("p.csv");
    let_cxx_string!(p = path.to_str().unwrap());
    s.write_particles(&p).unwrap_or_else(|e| panic!("{e}"));
    let csv = std::fs::read(&path).unwrap();
    // keep a dozen particles: the cases stay cheap
    let short: Vec<u8> = csv.split_inclusive(|&b| b == b'\n').take(13).flatten().copied().collect();
    let rows: [[f64; 4]; 3] = [[0.0, 0.0, 0.01, 0.04], [0.04, 0.0, 0.01, 0.04], [0.0, 0.04, -0.005, 0.04]];
    let dict = "{'descr': '<f8', 'fortran_order': False, 'shape': (3, 4), }";
    let header = format!("{dict:<117}\n");
    let mut npy = b"\x93NUMPY\x01\x00".to_vec();
    npy.extend((header.len() as u16).to_le_bytes());
    npy.extend(header.bytes());
    npy.extend(rows.iter().flatten().flat_map(|v| v.to_le_bytes()));
    vec![short, npy]
}

/// Restart states in the form `write_state` writes: of a solver that has seeded, and not.
fn state_files() -> Vec<Vec<u8>> {
    let text = "turned = 0.25\nremeshes = 3\nremoved = 17\nseeding_peak = 12.5\nseeding_attempts = 40\n\
                seeded_total = 800\nseeded_gamma = -0.125\nseeding_first_last = 39\n";
    vec![text.as_bytes().to_vec(), b"turned = 0.0\nremeshes = 0\nremoved = 0\n".to_vec()]
}

// ---------------------------------------------------------------------------------------
// The valid examples are valid (else the mutations would start from broken files).

#[test]
fn the_examples_are_valid() {
    let (s, dir) = vortex(true);
    assert!(s.has_enthalpy_dip() && s.particle_count() > 200, "{}", s.describe());
    for (k, bytes) in particle_files().iter().enumerate() {
        let path = dir.path().join(["p.csv", "p.npy"][k]);
        std::fs::write(&path, bytes).unwrap();
        let (mut t, _d) = vortex(false);
        let_cxx_string!(p = path.to_str().unwrap());
        t.read_particles(&p).unwrap_or_else(|e| panic!("{e}"));
        assert!(t.particle_count() >= 3);
    }
    for bytes in state_files() {
        let path = dir.path().join("s.toml");
        std::fs::write(&path, bytes).unwrap();
        let (mut t, _d) = solver_from(SEEDING2);
        let (cx, cy, size) = grid();
        t.seeding_create(&cx, &cy, &size).unwrap_or_else(|e| panic!("{e}"));
        let_cxx_string!(p = path.to_str().unwrap());
        t.read_state(&p).unwrap_or_else(|e| panic!("{e}"));
    }
    for text in [SEEDING, SEEDING2] {
        let (mut t, _d) = solver_from(text);
        let (cx, cy, size) = grid();
        assert!(!t.seeding_create(&cx, &cy, &size).unwrap_or_else(|e| panic!("{e}")).is_empty());
    }
    let (t, _d) = solver_from(&format!("{VORTEX}{SEEDING_TABLES}"));
    assert!(t.has_seeding() && !t.wants_particle_output() && t.initial_vortex() == "in-u");
}

// ---------------------------------------------------------------------------------------
// The properties.

proptest! {
    #![proptest_config(config())]

    /// `create` from a garbage coupling file (random bytes, or a valid one with lines
    /// truncated, duplicated or deleted and numbers replaced: a random byte in a number
    /// could ask for millions of particles, legitimately) or a path that is no file, with
    /// random ν and duration; then every call without a guard, and `circulation`.
    #[test]
    fn create(
        bytes in garbage(vec![VORTEX.into(), SEEDING.into(), SEEDING2.into(), format!("{VORTEX}{SEEDING_TABLES}").into()], false),
        at in place(&["vpmProperties.toml"]),
        nu in prop::sample::select(&[1e-4, 0.0, 1e-5, -1e-4, f64::NAN, f64::INFINITY, 1e300, 5e-324][..]),
        duration in prop::sample::select(&[1.0, 0.0, 10.0, -1.0, f64::NAN, f64::INFINITY, 1e300][..]),
        compressible in any::<bool>(),
    ) {
        let dir = tempfile::tempdir().unwrap();
        let path = put(dir.path(), &at, &bytes);
        let_cxx_string!(p = &path);
        let made = crate::solver::create(&p, nu, duration, compressible, 1);
        no_panic("create", &made)?;
        if let Ok(s) = made {
            plain_calls(&s);
            no_panic("circulation", &s.circulation())?;
        }
    }

    /// Point sets: create from random slices, then update, velocity and acceleration with
    /// random ids, times and output lengths, before or after the first advance.
    #[test]
    fn point_sets(
        advanced in any::<bool>(),
        xy in slices(2),
        gradient in any::<bool>(),
        ids in [id(), id(), id()],
        t in time(),
        outs in prop::collection::vec(0..26usize, 6),
        matched in prop::collection::vec(prop::bool::weighted(0.8), 6),
        tilde in prop::collection::vec(velocity(), 26),
    ) {
        let (mut s, _dir) = vortex(advanced);
        let made = s.point_set_create(&xy[0], &xy[1], gradient);
        no_panic("point_set_create", &made)?;
        let made = made.ok();
        no_panic("point_set_update", &s.point_set_update(ids[0].of(made), t))?;
        let n = xy[0].len();
        let lens: Vec<usize> = outs.iter().zip(&matched).map(|(&m, &same)| if same { n } else { m }).collect();
        let (mut u, mut v) = (vec![0.0; lens[0]], vec![0.0; lens[1]]);
        no_panic("point_set_velocity", &s.point_set_velocity(ids[1].of(made), &mut u, &mut v))?;
        let (ut, vt) = (&tilde[..lens[2].min(26)], &tilde[..lens[3].min(26)]);
        let (mut ax, mut ay) = (vec![0.0; lens[4]], vec![0.0; lens[5]]);
        let r = s.point_set_acceleration(ids[2].of(made), ut, vt, &mut ax, &mut ay);
        no_panic("point_set_acceleration", &r)?;
    }

    /// Segment sets: create from random ends, then update, sources, acceleration and
    /// Laplacian with random ids, times and lengths.
    #[test]
    fn segment_sets(
        advanced in any::<bool>(),
        ends in slices(4),
        ids in [id(), id(), id(), id()],
        t in time(),
        outs in prop::collection::vec(0..26usize, 5),
        tilde in prop::collection::vec(velocity(), 26),
        matched in prop::collection::vec(prop::bool::weighted(0.8), 5),
    ) {
        let (mut s, _dir) = vortex(advanced);
        let made = s.segment_set_create(&ends[0], &ends[1], &ends[2], &ends[3]);
        no_panic("segment_set_create", &made)?;
        let made = made.ok();
        no_panic("segment_set_update", &s.segment_set_update(ids[0].of(made), t))?;
        let n = ends[0].len();
        let lens: Vec<usize> = outs.iter().zip(&matched).map(|(&m, &same)| if same { n } else { m }).collect();
        let tl: Vec<&[f64]> = lens[..4].iter().map(|&m| &tilde[..m.min(26)]).collect();
        let mut out = vec![0.0; lens[4]];
        let r = s.segment_set_sources(ids[1].of(made), tl[0], tl[1], tl[2], tl[3], &mut out);
        no_panic("segment_set_sources", &r)?;
        let r = s.segment_set_acceleration(ids[2].of(made), tl[0], tl[1], tl[2], tl[3], &mut out);
        no_panic("segment_set_acceleration", &r)?;
        no_panic("segment_set_laplacian", &s.segment_set_laplacian(ids[3].of(made), &mut out))?;
    }

    /// ω̂ and the enthalpy dip at random points, and the dip's face values at random faces
    /// (face spacings h: ordinary, zero, negative, non-finite; see `known_face_dip_of_a_tiny_h`
    /// for the tiny ones left out).
    #[test]
    fn vorticity_and_dip(
        pts in slices(2),
        faces in slices(4),
        h in (0..24usize).prop_flat_map(|n| len_near(n).prop_flat_map(|m| prop::collection::vec(spacing(), m))),
        outs in prop::collection::vec(0..26usize, 3),
        matched in prop::collection::vec(prop::bool::weighted(0.8), 3),
        incompressible in prop::bool::weighted(0.2),
    ) {
        let (mut s, dir) = vortex(false);
        if incompressible {
            // particles without a dip, as an incompressible solver's
            let path = dir.path().join("p.csv");
            std::fs::write(&path, "x,y,gamma,sigma\n0,0,0.01,0.04\n0.04,0,0.01,0.04\n").unwrap();
            let_cxx_string!(p = path.to_str().unwrap());
            s.read_particles(&p).unwrap_or_else(|e| panic!("{e}"));
        }
        let len = |k: usize, n: usize| if matched[k] { n } else { outs[k] };
        let mut omega = vec![0.0; len(0, pts[0].len())];
        no_panic("vorticity_at", &s.vorticity_at(&pts[0], &pts[1], &mut omega))?;
        let mut out = vec![0.0; len(1, pts[0].len())];
        no_panic("enthalpy_dip", &s.enthalpy_dip(&pts[0], &pts[1], &mut out))?;
        let mut out = vec![0.0; len(2, faces[0].len())];
        let r = s.face_enthalpy_dip(&faces[0], &faces[1], &faces[2], &faces[3], &h, &mut out);
        no_panic("face_enthalpy_dip", &r)?;
    }

    /// Seeding: a line on a spoiled or random mesh, a random reference peak, due steps,
    /// and two seedings from random ω̃ of random length at random dt, with one or two lines
    /// or none.
    #[test]
    fn seeding(
        which in 0..3usize,
        (cx, cy, size) in cells(),
        peak in coord(),
        step in any::<usize>(),
        dts in [step(), step()],
        omega in (0..400usize).prop_flat_map(|n| prop::collection::vec(prop_oneof![
            6 => -20.0..20.0f64,
            1 => coord(),
        ], n)),
        exact in prop::bool::weighted(0.7),
    ) {
        let (mut s, _dir) = if which < 2 { solver_from([SEEDING, SEEDING2][which]) } else { vortex(false) };
        let band = s.seeding_create(&cx, &cy, &size);
        no_panic("seeding_create", &band)?;
        no_panic("seeding_reference", &s.seeding_reference(peak))?;
        no_panic("seeding_due", &s.seeding_due(step))?;
        // with `exact`, ω̃ of the band's length and dt = h / u_ref (the check of Eq. 26)
        let n = band.as_ref().map_or(omega.len(), Vec::len);
        let omega: Vec<f64> = if exact { omega.iter().cycle().take(n).copied().collect() } else { omega };
        for dt in dts {
            no_panic("seed", &s.seed(if exact { 0.02 } else { dt }, &omega))?;
        }
        no_panic("seeding_counts", &s.seeding_counts())?;
        // the particles seeded are advanced only from a tame ω̃: see
        // `known_particle_count_explodes`
        if omega.iter().all(|w| !w.is_finite() || w.abs() <= 20.0) {
            no_panic("advance", &s.advance_with(0.0, 0.02, still()))?;
        }
    }

    /// A restart's particle file: random bytes or a mutated valid file (CSV or .npy), or a
    /// path that is no file; what was read is then advanced and evaluated.
    #[test]
    fn read_particles(
        bytes in garbage(particle_files(), true),
        at in place(&["p.csv", "p.npy", "p.CSV", "p"]),
        dt in step(),
        pts in slices(2),
    ) {
        let (mut s, dir) = vortex(false);
        let path = put(dir.path(), &at, &bytes);
        let_cxx_string!(p = &path);
        no_panic("read_particles", &s.read_particles(&p))?;
        // advanced only if tame: see `known_particle_count_explodes` and
        // `known_remesh_of_a_far_particle`
        let q = s.coupler.particles();
        if q.gamma.iter().all(|g| g.abs() <= 1.0) && q.x.iter().chain(&q.y).all(|c| c.abs() <= 1e15) {
            no_panic("advance", &s.advance_with(0.0, dt, still()))?;
        }
        let mut omega = vec![0.0; pts[0].len()];
        no_panic("vorticity_at", &s.vorticity_at(&pts[0], &pts[1], &mut omega))?;
        let id = s.point_set_create(&pts[0], &pts[1], true);
        no_panic("point_set_create", &id)?;
        if let Ok(id) = id {
            no_panic("point_set_update", &s.point_set_update(id, 0.0))?;
        }
        plain_calls(&s);
        no_panic("circulation", &s.circulation())?;
        no_panic("write_particles", &s.write_particles(&p))?;
    }

    /// A restart state: random bytes or a mutated valid state, or a path that is no file,
    /// read by a solver with and without seeding. (The calls after it are in
    /// `state_then_step`: a state read here may hold the values of the known issues.)
    #[test]
    fn read_state(
        bytes in garbage(state_files(), true),
        at in place(&["vpmState.toml", "s"]),
        seeding in any::<bool>(),
    ) {
        let (mut s, dir) = if seeding { solver_from(SEEDING2) } else { vortex(false) };
        if seeding {
            let (cx, cy, size) = grid();
            s.seeding_create(&cx, &cy, &size).unwrap_or_else(|e| panic!("{e}"));
        }
        let path = put(dir.path(), &at, &bytes);
        let_cxx_string!(p = &path);
        no_panic("read_state", &s.read_state(&p))?;
        no_panic("write_state", &s.write_state(&p))?;
    }

    /// A restart state of random values (counters up to i64::MAX, the most TOML holds),
    /// then a seeding, an advance whose sampler removes particles, and a remesh.
    /// `seeding_first_last` stays at most `seeding_attempts`: see
    /// `known_state_first_last_after_attempts`.
    #[test]
    fn state_then_step(
        turned in prop_oneof![3 => 0.0..2.0f64, 1 => prop::sample::select(&[0.0, 1e300, 5e-324, f64::MAX][..])],
        counters in prop::collection::vec(prop_oneof![0..1000usize, 0..=i64::MAX as usize], 4),
        first_last in any::<Index>(),
        floats in [-1e3..1e3f64, -1e3..1e3f64],
        edge in coord(),
        seeding in any::<bool>(),
    ) {
        let (mut s, dir) = if seeding { solver_from(SEEDING2) } else { vortex(false) };
        let band = if seeding {
            let (cx, cy, size) = grid();
            s.seeding_create(&cx, &cy, &size).unwrap_or_else(|e| panic!("{e}")).len()
        } else {
            0
        };
        let attempts = counters[2];
        let text = format!(
            "turned = {turned:?}\nremeshes = {}\nremoved = {}\nseeding_peak = {:?}\nseeding_attempts = {attempts}\n\
             seeded_total = {}\nseeded_gamma = {:?}\nseeding_first_last = {}\n",
            counters[0],
            counters[1],
            floats[0].abs(),
            counters[3],
            floats[1],
            first_last.index(attempts + 1),
        );
        let path = dir.path().join("vpmState.toml");
        std::fs::write(&path, text).unwrap();
        let_cxx_string!(p = path.to_str().unwrap());
        no_panic("read_state", &s.read_state(&p))?;
        if seeding {
            let omega: Vec<f64> = (0..band).map(|k| (k % 7) as f64 - 3.0).collect();
            no_panic("seed", &s.seed(0.02, &omega))?;
        }
        let leave = Fuzzy { inside: Inside::Below(edge), ..still() };
        no_panic("advance", &s.advance_with(0.0, 0.01, leave))?;
        no_panic("advance", &s.advance_with(0.01, 0.01, still()))?;
        if seeding {
            no_panic("seeding_counts", &s.seeding_counts())?;
        }
    }

    /// `advance` with a sampler of random manners, at random t and dt, twice, then the
    /// particles' ω̂ and a point set.
    #[test]
    fn advance(
        samplers in [sampler(), sampler()],
        t in coord(),
        dts in [step(), step()],
        pts in slices(2),
    ) {
        let (mut s, _dir) = vortex(false);
        for (k, (sampler, dt)) in samplers.into_iter().zip(dts).enumerate() {
            no_panic("advance", &s.advance_with(t + k as f64 * 0.01, dt, sampler))?;
        }
        let mut omega = vec![0.0; pts[0].len()];
        no_panic("vorticity_at", &s.vorticity_at(&pts[0], &pts[1], &mut omega))?;
        let id = s.point_set_create(&pts[0], &pts[1], true);
        no_panic("point_set_create", &id)?;
        if let Ok(id) = id {
            no_panic("point_set_update", &s.point_set_update(id, t))?;
        }
    }
}

// ---------------------------------------------------------------------------------------
// Known issues: inputs that panic (some only with overflow checks, i.e. in the test
// profile; in release the arithmetic wraps and the result is silently wrong) or exhaust
// memory. Each is kept out of the generators above; the fixes are in rust-vpm.

/// A `[seeding] line` of finite but huge length (the config check asks only for finite,
/// distinct ends) makes `seeding_create` panic with "capacity overflow" in
/// `rust_vpm::coupling::seeding::line::SeedingLine::points` (N = round(L/h) points, cast to
/// usize, collected), also in release; a line of 1e7 m asks for 5e8 points (8 GB).
#[test]
fn known_seeding_line_too_long() {
    let text = "[particles]\nspacing = 0.02\n[seeding]\nline = [[0.0, -1e300], [0.0, 1e300]]\n";
    let (mut s, _dir) = solver_from(text);
    let (cx, cy, size) = grid();
    let r = s.seeding_create(&cx, &cy, &size);
    assert!(!r.as_ref().is_err_and(|e| e.to_string().contains(PANIC_TEXT)), "{:?}", r.err());
}

/// Seeding from a large ω̃ (1e5 1/s; up to about 1e90), then one `advance`: the
/// particles' spin calls for more sub-steps than `[substeps] max_count`, each sub-step
/// turns the cores by many radians and remeshes, and each remesh of the scattered particles
/// multiplies their number (M4′ puts each on 16 nodes): 14 particles become about 107,000
/// in 4 sub-steps, and with the default max_count = 64 the process runs out of memory (an
/// abort, not an error). `Lattice::remesh` / `Coupler::advance` have no particle limit
/// (`MAX_PARTICLES` is checked only when seeding vortices). The same follows from a
/// particle file with |Γ| ≳ 1e3 read by `read_particles`.
#[test]
fn known_particle_count_explodes() {
    let (mut s, _dir) = solver_from(&format!("{SEEDING}[substeps]\nmax_count = 4\n"));
    let (cx, cy, size) = grid();
    let band = s.seeding_create(&cx, &cy, &size).unwrap();
    let omega: Vec<f64> = band.iter().map(|&i| if cy[i].abs() < 0.1 { 1e5 } else { 0.0 }).collect();
    let seeded = s.seed(0.02, &omega).unwrap();
    let r = s.advance_with(0.0, 0.02, still());
    let n = s.particle_count();
    assert!(r.is_err() || n <= 100 * seeded, "one advance: {seeded} particles became {n}");
}

/// A particle farther than 9.2e18 lattice spacings from the lattice origin (e.g. x = 1e300
/// in a restart's particle file, or carried there by a huge ũ): at the next remesh
/// `Lattice::remesh` (rust-vpm/src/lagrangian/remesh.rs) casts x/h to i64 (saturating) and
/// adds the stencil offset, "attempt to add with overflow" with overflow checks; in
/// release the index wraps and the particle's circulation is silently dropped (its M4′
/// weights are 0).
#[test]
fn known_remesh_of_a_far_particle() {
    let (mut s, dir) = vortex(false);
    let particles = dir.path().join("p.csv");
    std::fs::write(&particles, "x,y,gamma,sigma\n0,0,0.01,0.04\n1e300,0,0.01,0.04\n").unwrap();
    let state = dir.path().join("s.toml");
    // a remesh is due at the next step
    std::fs::write(&state, "turned = 1e9\nremeshes = 0\nremoved = 0\n").unwrap();
    let_cxx_string!(p = particles.to_str().unwrap());
    let_cxx_string!(q = state.to_str().unwrap());
    s.read_particles(&p).unwrap();
    s.read_state(&q).unwrap();
    let r = s.advance_with(0.0, 0.01, still());
    assert!(!r.as_ref().is_err_and(|e| e.to_string().contains(PANIC_TEXT)), "{:?}", r.err());
    let gamma: f64 = s.coupler.particles().gamma.iter().sum();
    assert!(r.is_err() || (gamma - 0.02).abs() < 1e-9, "circulation 0.02 became {gamma}");
}

/// `face_enthalpy_dip` at a face near the particles with a tiny spacing h: the samples per
/// side, ceil(span/h) + 1 (rust-vpm/src/coupling/dip.rs, `face_enthalpy_dip`), overflow
/// for h = 5e-324 ("attempt to add with overflow" with overflow checks; in release 0
/// samples and a face value of 0); for 1e-9 < h < 1e-4 the call takes O(span/h) time and
/// memory (h = 1e-9: about 2e9 samples, 48 GB). h is not checked against a lower bound.
#[test]
fn known_face_dip_of_a_tiny_h() {
    let (s, _dir) = vortex(false);
    let mut out = [0.0];
    let r = s.face_enthalpy_dip(&[0.01], &[0.0], &[1.0], &[0.0], &[5e-324], &mut out);
    assert!(!r.as_ref().is_err_and(|e| e.to_string().contains(PANIC_TEXT)), "{:?}", r.err());
}

/// A restart state with `seeding_first_last` > `seeding_attempts` (accepted by
/// `read_state`), then a seeding with a `second_line` at which the first line seeds
/// nothing: `Seeder::seed`
/// (rust-vpm/src/coupling/seeding/seeder.rs) computes `attempts - first_last`, "attempt to
/// subtract with overflow" with overflow checks; in release it wraps and the second line is
/// silently skipped.
#[test]
fn known_state_first_last_after_attempts() {
    let (mut s, dir) = solver_from(SEEDING2);
    let (cx, cy, size) = grid();
    let band = s.seeding_create(&cx, &cy, &size).unwrap();
    let state = dir.path().join("s.toml");
    std::fs::write(&state, "turned = 0.0\nremeshes = 0\nremoved = 0\nseeding_attempts = 0\nseeding_first_last = 5\n")
        .unwrap();
    let_cxx_string!(q = state.to_str().unwrap());
    // such a state is refused, naming the key and its line
    let e = s.read_state(&q).unwrap_err().to_string();
    assert!(e.contains("s.toml:5:") && e.contains("seeding_first_last"), "{e}");
    // and the seeder, never given it, seeds as from a fresh start
    let r = s.seed(0.02, &vec![0.0; band.len()]);
    assert!(!r.as_ref().is_err_and(|e| e.to_string().contains(PANIC_TEXT)), "{:?}", r.err());
}
