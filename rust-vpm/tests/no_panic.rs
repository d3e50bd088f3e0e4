//! No panic on any input (issue 22, part 4): every reader of user input returns `Ok` or a
//! typed [`VpmError`] whose text names the file, and, for a parse or configuration error, a
//! line of the file; none of them panics. The readers: the coupling file
//! ([`CouplingConfig::from_toml_str`]), the scene file ([`SceneConfig::from_toml_str`]), the
//! particle and target files ([`io::read_particles`], [`io::read_targets`], CSV and `.npy`,
//! chosen by the extension) and the restart state ([`CouplerState::read`]).
//!
//! Inputs, from three kinds of generator:
//! - (a) random bytes, and random text over the characters that mean something to the
//!   parser (brackets, quotes, `=`, `,`, `#`, digits, newlines, ...);
//! - (b) mutations of a valid file, one to four in a row: truncation at a random byte, a
//!   random byte replaced or inserted, a random line duplicated, deleted or swapped with
//!   another, a number replaced by `nan`, `inf`, `1e400`, `-0`, a huge integer, ...; a
//!   known token replaced (a TOML table header, a NumPy dtype, shape or order); for `.npy`,
//!   a stored value overwritten by NaN, ±inf, −0, a subnormal, ±f64::MAX;
//! - (c) TOML only: the valid key set of every table, one to three keys left out or given a
//!   random value of any type (integers, floats with nan/inf, strings, booleans, dates,
//!   nested arrays and inline tables).
//!
//! An `Ok` is checked too: particles and targets read are finite (σ > 0).
//!
//! Case counts: 256 cases per property ([`CASES`]; the environment's `PROPTEST_CASES`
//! overrides it), 17 properties, 4,352 cases in all: coupling file 3 × 256 (a, b, c), scene
//! file 3 × 256, particle CSV 2 × 256 (a, b), particle `.npy` 2 × 256, target CSV 2 × 256,
//! target `.npy` 2 × 256, restart state 3 × 256; plus three plain tests that the valid
//! examples are valid, and one test of a problem they found (a TOML syntax error with an
//! empty message, now given one).
//! The seed is fixed (`PROPTEST_RNG_SEED` sets another, for a longer hunt with new cases),
//! so a run is reproducible; no regression files are written. About a second in release.

use proptest::prelude::*;
use proptest::sample::Index;
use proptest::test_runner::RngSeed;
use rust_vpm::{io, CouplerState, CouplingConfig, SceneConfig, VpmError};
use std::path::{Path, PathBuf};

/// Cases per property.
const CASES: u32 = 256;

fn config() -> ProptestConfig {
    let cases = std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(CASES);
    let mut c = ProptestConfig::with_cases(cases);
    c.failure_persistence = None;
    if std::env::var_os("PROPTEST_RNG_SEED").is_none() {
        c.rng_seed = RngSeed::Fixed(0x22_04);
    }
    c
}

// ---------------------------------------------------------------------------------------
// Valid files.

/// A coupling file with every table and key ([`COUPLING_KEYS`] as text).
fn coupling_text() -> String {
    toml_text(COUPLING_KEYS)
}

/// A scene file with every table and key.
fn scene_text() -> String {
    toml_text(SCENE_KEYS)
}

/// Tables (name, array of tables?, keys with valid values).
type Schema = &'static [(&'static str, bool, &'static [(&'static str, &'static str)])];

const COUPLING_KEYS: Schema = &[
    ("particles", false, &[("spacing", "0.02"), ("overlap", "0.5")]),
    ("fmm", false, &[("tol", "1e-6"), ("method", "\"auto\"")]),
    ("diffusion", false, &[("enabled", "true")]),
    ("free_stream", false, &[("u", "1.0"), ("v", "-0.5")]),
    (
        "vortex",
        true,
        &[
            ("kind", "\"lamb-oseen\""),
            ("x", "0.0"),
            ("y", "0.5"),
            ("gamma", "0.5"),
            ("core_radius", "0.1"),
            ("radius", "0.4"),
        ],
    ),
    ("vortex", true, &[("kind", "\"point\""), ("x", "1"), ("y", "-2.5e-1"), ("gamma", "-0.1")]),
    ("remesh", false, &[("rotation", "1.0"), ("drop_below", "1e-6")]),
    (
        "seeding",
        false,
        &[
            ("line", "[[0.0, -0.5], [0.0, 0.5]]"),
            ("every", "1"),
            ("relative_threshold", "0.01"),
            ("absolute_threshold", "0.0"),
            ("margin", "2"),
            ("dissipation", "0.001"),
            ("idw_power", "7.0"),
            ("neighbours", "8"),
            ("u_ref", "1.0"),
            ("overlap_correction", "false"),
            ("second_line", "[[0.1, -0.5], [0.1, 0.5]]"),
        ],
    ),
    ("sources", false, &[("laplacian", "\"auto\""), ("energy", "\"on\"")]),
    ("output", false, &[("particles", "true")]),
    ("initial", false, &[("vortex", "\"superposed\"")]),
    ("substeps", false, &[("max_rotation", "0.5"), ("max_count", "64")]),
];

const SCENE_KEYS: Schema = &[
    ("time", false, &[("dt", "0.01"), ("steps", "11")]),
    ("fmm", false, &[("tol", "1e-6"), ("method", "\"fmm\"")]),
    ("diffusion", false, &[("enabled", "true"), ("nu", "1e-3")]),
    ("particles", false, &[("spacing", "0.02"), ("overlap", "0.5")]),
    ("free_stream", false, &[("u", "1.0"), ("v", "0.0")]),
    (
        "vortex",
        true,
        &[("kind", "\"scully\""), ("x", "0"), ("y", "0.5"), ("gamma", "1"), ("core_radius", "0.1"), ("radius", "0.5")],
    ),
    ("remesh", false, &[("rotation", "0.5"), ("drop_below", "1e-6")]),
    ("output", false, &[("dir", "\"out\""), ("every", "5"), ("csv", "true"), ("vtk", "false")]),
];

const STATE_KEYS: Schema = &[(
    "",
    false,
    &[
        ("turned", "0.25"),
        ("remeshes", "3"),
        ("removed", "17"),
        ("seeding_peak", "12.5"),
        ("seeding_attempts", "40"),
        ("seeded_total", "800"),
        ("seeded_gamma", "-0.125"),
        ("seeding_first_last", "39"),
    ],
)];

fn toml_text(schema: Schema) -> String {
    let values: Vec<Vec<Option<String>>> =
        schema.iter().map(|(_, _, keys)| keys.iter().map(|(_, v)| Some(v.to_string())).collect()).collect();
    toml_from(schema, &values)
}

/// The TOML text of `schema` with `values` (None: the key left out).
fn toml_from(schema: Schema, values: &[Vec<Option<String>>]) -> String {
    let mut s = String::new();
    for ((table, array, keys), vals) in schema.iter().zip(values) {
        match (table.is_empty(), array) {
            (true, _) => {}
            (false, true) => s.push_str(&format!("[[{table}]]\n")),
            (false, false) => s.push_str(&format!("[{table}]\n")),
        }
        for ((key, _), v) in keys.iter().zip(vals) {
            if let Some(v) = v {
                s.push_str(&format!("{key} = {v}\n"));
            }
        }
    }
    s
}

fn state_text() -> String {
    toml_text(STATE_KEYS)
}

const PARTICLES_CSV: &str = "# particles, by hand\nx,y,gamma,sigma,h_dip\n0.0,0.0,0.5,0.02,-1.5\n\
                             0.02,-0.01,0.25,0.02,-0.75\n\n# a comment\n-1e-3,2.5e2,-3.0,0.05,0\n";
const PARTICLES_CSV_PLAIN: &str = " sigma , gamma ,x,y\r\n0.1,1,0,0\r\n0.25,-2,3e-7,4\r\n5e-324,1.5,-0,1e300\r\n";
const TARGETS_CSV: &str = "# probes\n y , x\n2,1\n\n-0.5,3e-7\n1e-300,-1.7976931348623157e308\n";

/// A `.npy` float64 file of `shape` (rows, columns) holding `data` in the given order.
fn npy_bytes(rows: usize, cols: usize, fortran: bool, data: &[f64]) -> Vec<u8> {
    let dict = format!(
        "{{'descr': '<f8', 'fortran_order': {}, 'shape': ({rows}, {cols}), }}",
        if fortran { "True" } else { "False" }
    );
    // magic (6) + version (2) + length (2) + dict + padding + '\n' is a multiple of 64
    let unpadded = 10 + dict.len() + 1;
    let header = format!("{dict:<width$}\n", width = dict.len() + unpadded.div_ceil(64) * 64 - unpadded);
    let mut bytes = b"\x93NUMPY\x01\x00".to_vec();
    bytes.extend((header.len() as u16).to_le_bytes());
    bytes.extend(header.into_bytes());
    for v in data {
        bytes.extend(v.to_le_bytes());
    }
    bytes
}

/// Valid particle files (.npy): C order, Fortran order.
fn particles_npy() -> Vec<Vec<u8>> {
    let rows = [[0.0, 0.0, 0.5, 0.02], [0.02, -0.01, 0.25, 0.02], [-1e-3, 2.5e2, -3.0, 0.05]];
    let c: Vec<f64> = rows.iter().flatten().copied().collect();
    let f: Vec<f64> = (0..4).flat_map(|j| rows.iter().map(move |r| r[j])).collect();
    vec![npy_bytes(3, 4, false, &c), npy_bytes(3, 4, true, &f)]
}

fn targets_npy() -> Vec<Vec<u8>> {
    let c = [1.0, 2.0, 3e-7, -0.5, -1e300, 5e-324];
    let f = [1.0, 3e-7, -1e300, 2.0, -0.5, 5e-324];
    vec![npy_bytes(3, 2, false, &c), npy_bytes(3, 2, true, &f)]
}

// ---------------------------------------------------------------------------------------
// The checks.

/// `e` names the file `path`: a parse or config error as "path:line:column: message" with
/// the line within `bytes`, a format or I/O error as "path: message"; any other variant
/// names no file and fails the property.
fn names_the_file(e: &VpmError, path: &Path, bytes: &[u8]) -> Result<(), TestCaseError> {
    let shown = e.to_string();
    let p = path.display().to_string();
    let lines = bytes.iter().filter(|&&b| b == b'\n').count() + 1;
    match e {
        VpmError::Parse { path: ep, line, column, message } | VpmError::Config { path: ep, line, column, message } => {
            prop_assert_eq!(ep.as_path(), path);
            prop_assert!(shown.starts_with(&format!("{p}:{line}:{column}: ")), "{}", shown);
            prop_assert!((1..=lines).contains(line), "line {} of a file of {} lines: {}", line, lines, shown);
            // (The message may be empty: see `a_toml_syntax_error_says_what_is_wrong`.)
            let _ = message;
            prop_assert!(*column >= 1, "{}", shown);
        }
        VpmError::Format { path: ep, message } => {
            prop_assert_eq!(ep.as_path(), path);
            prop_assert!(shown.starts_with(&format!("{p}: ")) && !message.trim().is_empty(), "{}", shown);
        }
        VpmError::Io { path: ep, .. } => {
            prop_assert_eq!(ep.as_path(), path);
            prop_assert!(shown.starts_with(&format!("{p}: ")), "{}", shown);
        }
        other => prop_assert!(false, "an error that names no file: {:?} ({})", other, shown),
    }
    Ok(())
}

/// A TOML reader (coupling or scene) on `bytes` (as text, invalid UTF-8 replaced).
fn check_toml<T>(parse: fn(&str, &Path) -> rust_vpm::Result<T>, bytes: &[u8]) -> Result<(), TestCaseError> {
    let text = String::from_utf8_lossy(bytes);
    let path = Path::new("case/constant/vpmProperties.toml");
    match parse(&text, path) {
        Ok(_) => Ok(()),
        Err(e) => names_the_file(&e, path, text.as_bytes()),
    }
}

fn check_coupling(bytes: &[u8]) -> Result<(), TestCaseError> {
    check_toml(CouplingConfig::from_toml_str, bytes)
}

fn check_scene(bytes: &[u8]) -> Result<(), TestCaseError> {
    check_toml(SceneConfig::from_toml_str, bytes)
}

/// `bytes` written to a fresh file `name`.
fn written(name: &str, bytes: &[u8]) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let path = dir.path().join(name);
    std::fs::write(&path, bytes).expect("write the case");
    (dir, path)
}

fn check_particles(name: &str, bytes: &[u8]) -> Result<(), TestCaseError> {
    let (_dir, path) = written(name, bytes);
    match io::read_particles(&path) {
        Ok(p) => {
            prop_assert!(p.validate().is_ok(), "particles read that are not valid: {:?}", p.validate());
            Ok(())
        }
        Err(e) => names_the_file(&e, &path, bytes),
    }
}

fn check_targets(name: &str, bytes: &[u8]) -> Result<(), TestCaseError> {
    let (_dir, path) = written(name, bytes);
    match io::read_targets(&path) {
        Ok((x, y)) => {
            prop_assert_eq!(x.len(), y.len());
            prop_assert!(x.iter().chain(&y).all(|v| v.is_finite()), "targets read that are not finite");
            Ok(())
        }
        Err(e) => names_the_file(&e, &path, bytes),
    }
}

fn check_state(bytes: &[u8]) -> Result<(), TestCaseError> {
    let (_dir, path) = written("vpmState.toml", bytes);
    match CouplerState::read(&path) {
        Ok(_) => Ok(()),
        Err(e) => names_the_file(&e, &path, bytes),
    }
}

// ---------------------------------------------------------------------------------------
// Generators.

/// (a) Random bytes.
fn random_bytes() -> impl Strategy<Value = Vec<u8>> {
    prop::collection::vec(any::<u8>(), 0..600)
}

/// (a) Random text over the characters that mean something to TOML and CSV readers.
fn random_text() -> impl Strategy<Value = Vec<u8>> {
    const ALPHABET: &[u8] = b"[]{}=\"',.#\n\r\t 0123456789+-_eExyzabcgmsnaftrui:\\";
    prop::collection::vec(prop::sample::select(ALPHABET), 0..400)
}

/// (a) Either.
fn random_input() -> impl Strategy<Value = Vec<u8>> {
    prop_oneof![random_bytes(), random_text()]
}

/// Replacements for a number: non-finite, out of range, negative zero, huge integers and
/// things that only look like numbers.
const ODD_NUMBERS: &[&str] = &[
    "nan",
    "NaN",
    "-nan",
    "+nan",
    "inf",
    "-inf",
    "+inf",
    "infinity",
    "1e400",
    "-1e400",
    "1e-400",
    "-0",
    "-0.0",
    "0",
    "0.0",
    "5e-324",
    "1.7976931348623157e308",
    "-1.7976931348623157e308",
    "9223372036854775807",
    "9223372036854775808",
    "-9223372036854775808",
    "-9223372036854775809",
    "18446744073709551615",
    "18446744073709551616",
    "4611686018427387904",
    "340282366920938463463374607431768211456",
    "1e19",
    "1_000",
    "0x10",
    "1e",
    ".",
    "--1",
    "1.2.3",
    "",
];

/// A change to a file's bytes.
#[derive(Debug, Clone)]
enum Mutation {
    Truncate(Index),
    ReplaceByte(Index, u8),
    InsertByte(Index, u8),
    DuplicateLine(Index),
    DeleteLine(Index),
    SwapLines(Index, Index),
    ReplaceNumber(Index, &'static str),
    /// Replace the first occurrence of a token (from the file type's list).
    ReplaceToken(&'static str, &'static str),
    /// `.npy`: overwrite the k-th stored float64.
    OverwriteF64(Index, f64),
}

/// Byte ranges of the lines, each with its '\n'.
fn line_ranges(b: &[u8]) -> Vec<std::ops::Range<usize>> {
    let mut out = Vec::new();
    let mut start = 0;
    for (i, &c) in b.iter().enumerate() {
        if c == b'\n' {
            out.push(start..i + 1);
            start = i + 1;
        }
    }
    if start < b.len() {
        out.push(start..b.len());
    }
    out
}

/// Byte ranges of the numbers: an optional '-', digits, '.', exponent.
fn number_ranges(b: &[u8]) -> Vec<std::ops::Range<usize>> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let prev_word = i > 0 && (b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_' || b[i - 1] == b'.');
        if b[i].is_ascii_digit() && !prev_word {
            let start = if i > 0 && b[i - 1] == b'-' { i - 1 } else { i };
            let mut j = i;
            while j < b.len()
                && (b[j].is_ascii_digit()
                    || matches!(b[j], b'.' | b'e' | b'E')
                    || (matches!(b[j], b'-' | b'+') && matches!(b[j - 1], b'e' | b'E')))
            {
                j += 1;
            }
            out.push(start..j);
            i = j;
        } else {
            i += 1;
        }
    }
    out
}

fn apply(b: &mut Vec<u8>, m: &Mutation) {
    match m {
        Mutation::Truncate(at) => b.truncate(at.index(b.len() + 1)),
        Mutation::ReplaceByte(at, v) if !b.is_empty() => {
            let i = at.index(b.len());
            b[i] = *v;
        }
        Mutation::InsertByte(at, v) => b.insert(at.index(b.len() + 1), *v),
        Mutation::DuplicateLine(at) => {
            let lines = line_ranges(b);
            if !lines.is_empty() {
                let r = lines[at.index(lines.len())].clone();
                let mut line = b[r.clone()].to_vec();
                if line.last() != Some(&b'\n') {
                    line.insert(0, b'\n');
                }
                b.splice(r.end..r.end, line);
            }
        }
        Mutation::DeleteLine(at) => {
            let lines = line_ranges(b);
            if !lines.is_empty() {
                b.drain(lines[at.index(lines.len())].clone());
            }
        }
        Mutation::SwapLines(i, j) => {
            let lines = line_ranges(b);
            if lines.len() >= 2 {
                let (mut i, mut j) = (i.index(lines.len()), j.index(lines.len()));
                if i > j {
                    std::mem::swap(&mut i, &mut j);
                }
                if i != j {
                    let (a, c) = (lines[i].clone(), lines[j].clone());
                    let mut out = b[..a.start].to_vec();
                    out.extend_from_slice(&b[c.clone()]);
                    out.extend_from_slice(&b[a.end..c.start]);
                    out.extend_from_slice(&b[a]);
                    out.extend_from_slice(&b[c.end..]);
                    *b = out;
                }
            }
        }
        Mutation::ReplaceNumber(at, with) => {
            let numbers = number_ranges(b);
            if !numbers.is_empty() {
                let r = numbers[at.index(numbers.len())].clone();
                b.splice(r, with.bytes());
            }
        }
        Mutation::ReplaceToken(from, to) => {
            if let Some(i) = b.windows(from.len()).position(|w| w == from.as_bytes()) {
                b.splice(i..i + from.len(), to.bytes());
            }
        }
        Mutation::OverwriteF64(at, v) => {
            if b.len() >= 10 && b.starts_with(b"\x93NUMPY") {
                let start = 10 + u16::from_le_bytes([b[8], b[9]]) as usize;
                let words = b.len().saturating_sub(start) / 8;
                if words > 0 {
                    let k = start + 8 * at.index(words);
                    b[k..k + 8].copy_from_slice(&v.to_le_bytes());
                }
            }
        }
        Mutation::ReplaceByte(..) => {}
    }
}

/// The values a stored float64 is overwritten with.
fn odd_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(-f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(-0.0),
        Just(0.0),
        Just(5e-324),
        Just(-5e-324),
        Just(f64::MAX),
        Just(f64::MIN),
        Just(-1.0),
        any::<f64>(),
    ]
}

/// One mutation; `tokens` are the file type's token replacements, `npy` adds overwritten
/// values.
fn mutation(tokens: &'static [(&'static str, &'static str)], npy: bool) -> BoxedStrategy<Mutation> {
    let generic = prop_oneof![
        1 => any::<Index>().prop_map(Mutation::Truncate),
        1 => (any::<Index>(), any::<u8>()).prop_map(|(i, v)| Mutation::ReplaceByte(i, v)),
        1 => (any::<Index>(), any::<u8>()).prop_map(|(i, v)| Mutation::InsertByte(i, v)),
        1 => any::<Index>().prop_map(Mutation::DuplicateLine),
        1 => any::<Index>().prop_map(Mutation::DeleteLine),
        1 => (any::<Index>(), any::<Index>()).prop_map(|(i, j)| Mutation::SwapLines(i, j)),
        3 => (any::<Index>(), prop::sample::select(ODD_NUMBERS)).prop_map(|(i, s)| Mutation::ReplaceNumber(i, s)),
        2 => prop::sample::select(tokens).prop_map(|(a, b)| Mutation::ReplaceToken(a, b)),
    ];
    if npy {
        prop_oneof![4 => generic, 2 => (any::<Index>(), odd_f64()).prop_map(|(i, v)| Mutation::OverwriteF64(i, v))]
            .boxed()
    } else {
        generic.boxed()
    }
}

/// (b) One of `valid` with one to four mutations.
fn mutated(
    valid: Vec<Vec<u8>>,
    tokens: &'static [(&'static str, &'static str)],
    npy: bool,
) -> impl Strategy<Value = Vec<u8>> {
    (prop::sample::select(valid), prop::collection::vec(mutation(tokens, npy), 1..5)).prop_map(|(mut b, ms)| {
        for m in &ms {
            apply(&mut b, m);
        }
        b
    })
}

const TOML_TOKENS: &[(&str, &str)] = &[
    ("[particles]", "[[particles]]"),
    ("[[vortex]]", "[vortex]"),
    ("[[vortex]]", "[[vortex]]\n[[vortex]]"),
    ("[seeding]", "[seeding.line]"),
    ("[fmm]", "fmm = 1\n[fmm]"),
    ("[time]", "[time.dt]"),
    (" = ", " == "),
    (" = ", " "),
    ("\"", ""),
    ("\"", "'''"),
    ("true", "1"),
    ("false", "\"false\""),
    ("\"auto\"", "auto"),
    ("\"lamb-oseen\"", "\"Lamb-Oseen\""),
    ("\"point\"", "\"\""),
    ("[[0.0, -0.5], [0.0, 0.5]]", "[[0.0, -0.5]]"),
    ("[[0.0, -0.5], [0.0, 0.5]]", "[[0.0, -0.5], [0.0, 0.5], [1.0, 1.0]]"),
    ("[[0.0, -0.5], [0.0, 0.5]]", "[0.0, -0.5, 0.0, 0.5]"),
    ("[[0.1, -0.5], [0.1, 0.5]]", "[[0.1, -0.5], [0.1, -0.5]]"),
    ("spacing", "spacnig"),
    ("dt", "dt.x"),
    ("\n", "\r\n"),
    ("\n", "\r"),
    ("0.5", "1979-05-27T07:32:00Z"),
    ("remeshes", "remeshes.x"),
    ("turned", "\"turned\""),
];

const CSV_TOKENS: &[(&str, &str)] = &[
    ("x,y", "x,x"),
    ("x,y", "x;y"),
    ("sigma", "sigma,sigma"),
    ("sigma", "h_dip"),
    ("h_dip", "h_dip,h_dip"),
    ("gamma", "w"),
    (",", ""),
    (",", ",,"),
    (",", "\""),
    ("\n", "\r"),
    ("\n", "\r\n"),
    ("#", ""),
    ("0.", "\u{feff}0."),
    ("x", "\u{feff}x"),
];

const NPY_TOKENS: &[(&str, &str)] = &[
    ("'<f8'", "'<f4'"),
    ("'<f8'", "'>f8'"),
    ("'<f8'", "'<i8'"),
    ("'<f8'", "'|O'"),
    ("'<f8'", "'<c16'"),
    ("'<f8'", "[('a', '<f8'), ('b', '<f8')]"),
    ("'<f8'", "'<f8', 'descr': '<f4'"),
    ("False", "True"),
    ("True", "False"),
    ("False", "None"),
    ("(3, 4)", "(4611686018427387904, 4)"),
    ("(3, 4)", "(18446744073709551615, 4)"),
    ("(3, 4)", "(3074457345618258602, 6)"),
    ("(3, 4)", "(0, 4)"),
    ("(3, 4)", "(4, 3)"),
    ("(3, 4)", "(12,)"),
    ("(3, 4)", "()"),
    ("(3, 4)", "(3, 4, 1)"),
    ("(3, 4)", "(-1, 4)"),
    ("(3, 2)", "(9223372036854775807, 2)"),
    ("(3, 2)", "(2, 3)"),
    ("(3, 2)", "(6,)"),
    ("NUMPY\x01", "NUMPY\x02"),
    ("NUMPY\x01", "NUMPY\x03"),
    ("NUMPY", "NUMPI"),
    ("{", "["),
    ("}", ""),
];

/// (c) A random TOML value of any type.
fn toml_value() -> impl Strategy<Value = String> {
    let leaf = prop_oneof![
        any::<i64>().prop_map(|v| v.to_string()),
        any::<f64>().prop_map(toml_float),
        prop::sample::select(
            &[
                "nan",
                "+nan",
                "-nan",
                "inf",
                "+inf",
                "-inf",
                "-0.0",
                "0",
                "-0",
                "1e400",
                "1e-400",
                "9223372036854775807",
                "-9223372036854775808",
                "0x7fffffffffffffff",
                "0o777",
                "0b1",
                "1979-05-27T07:32:00Z",
                "1979-05-27",
                "07:32:00",
                "\"\"",
                "''",
                "\"nan\"",
                "\"1.0\"",
                "true",
                "false",
                "[]",
                "{}",
                "[[]]",
                "[1, \"a\"]",
                "\"fmm\"",
                "\"off\"",
                "\"point\"",
                "\"in-u\"",
            ][..]
        )
        .prop_map(str::to_string),
        "[a-z\\-]{0,12}".prop_map(|s| format!("\"{s}\"")),
        any::<bool>().prop_map(|b| b.to_string()),
    ]
    .boxed();
    let nested = leaf.clone().prop_recursive(2, 12, 4, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..4).prop_map(|v| format!("[{}]", v.join(", "))),
            prop::collection::vec(("[a-z_]{1,8}", inner), 0..3).prop_map(|kv| {
                let items: Vec<String> = kv.iter().map(|(k, v)| format!("{k} = {v}")).collect();
                format!("{{ {} }}", items.join(", "))
            }),
        ]
    });
    // mostly scalars, which the parse often accepts, so that the checks after it run
    prop_oneof![3 => leaf, 1 => nested]
}

/// A float as TOML writes it (`nan`, `inf`, and always with a '.' or an exponent).
fn toml_float(v: f64) -> String {
    if v.is_nan() {
        "nan".into()
    } else if v.is_infinite() {
        if v > 0.0 { "inf" } else { "-inf" }.into()
    } else {
        format!("{v:?}")
    }
}

/// (c) The key set of `schema` with valid values, of which one to three are left out (one
/// in five) or given a random value of any type, so that the checks after the parse are
/// reached too.
fn wrong_types(schema: Schema) -> impl Strategy<Value = Vec<u8>> {
    let change = prop_oneof![1 => Just(None), 4 => toml_value().prop_map(Some)];
    prop::collection::vec((any::<Index>(), change), 1..4).prop_map(move |changes| {
        let mut values: Vec<Vec<Option<String>>> =
            schema.iter().map(|(_, _, keys)| keys.iter().map(|(_, v)| Some(v.to_string())).collect()).collect();
        let slots: Vec<(usize, usize)> =
            values.iter().enumerate().flat_map(|(t, keys)| (0..keys.len()).map(move |k| (t, k))).collect();
        for (at, value) in changes {
            let (t, k) = slots[at.index(slots.len())];
            values[t][k] = value;
        }
        toml_from(schema, &values).into_bytes()
    })
}

// ---------------------------------------------------------------------------------------
// The valid examples are valid (else the mutations would start from broken files).

#[test]
fn the_valid_toml_files_parse() {
    let path = Path::new("t.toml");
    let c = CouplingConfig::from_toml_str(&coupling_text(), path).unwrap_or_else(|e| panic!("{e}"));
    assert!(c.seeding.is_some_and(|s| s.second_line.is_some()) && c.vortices.len() == 2);
    let s = SceneConfig::from_toml_str(&scene_text(), path).unwrap_or_else(|e| panic!("{e}"));
    assert!(s.remesh.is_some() && s.output.is_some() && s.diffusion.is_some());
    let (_dir, p) = written("vpmState.toml", state_text().as_bytes());
    assert_eq!(CouplerState::read(&p).unwrap().seeding_first_last, 39);
}

#[test]
fn the_valid_particle_files_read() {
    for (name, bytes) in [("p.csv", PARTICLES_CSV.as_bytes().to_vec()), ("q.csv", PARTICLES_CSV_PLAIN.into())]
        .into_iter()
        .chain(particles_npy().into_iter().map(|b| ("p.npy", b)))
    {
        let (_dir, path) = written(name, &bytes);
        let p = io::read_particles(&path).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(p.len(), 3, "{name}");
        assert!(p.gamma.iter().any(|g| g.abs() > 1.0), "{name}: {:?}", p.gamma);
    }
}

#[test]
fn the_valid_target_files_read() {
    for (name, bytes) in std::iter::once(("t.csv", TARGETS_CSV.as_bytes().to_vec()))
        .chain(targets_npy().into_iter().map(|b| ("t.npy", b)))
    {
        let (_dir, path) = written(name, &bytes);
        let (x, y) = io::read_targets(&path).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!((x.len(), y.len()), (3, 3), "{name}");
    }
}

/// Found by the properties below: a TOML syntax error that the toml crate reports without a
/// message, e.g. a value missing at the end of the file (`steps = `) or a bare carriage
/// return, reached the user as "file:line:column: " with nothing after it;
/// `config::syntax_message` now says what it is.
#[test]
fn a_toml_syntax_error_says_what_is_wrong() {
    for text in ["[time]\ndt = 0.01\nsteps = ", "\r[", "[particles]\nspacing = 0.02\nsigma ="] {
        let path = Path::new("t.toml");
        let (_dir, state) = written("vpmState.toml", text.as_bytes());
        let errors = [
            CouplingConfig::from_toml_str(text, path).unwrap_err(),
            SceneConfig::from_toml_str(text, path).unwrap_err(),
            CouplerState::read(&state).unwrap_err(),
        ];
        for e in errors {
            match &e {
                VpmError::Config { message, .. } | VpmError::Parse { message, .. } => {
                    assert!(!message.trim().is_empty(), "{text:?}: '{e}' says not what is wrong")
                }
                other => panic!("{text:?}: {other:?}"),
            }
        }
    }
}

// ---------------------------------------------------------------------------------------
// The properties.

proptest! {
    #![proptest_config(config())]

    /// Coupling file, (a): random bytes and text.
    #[test]
    fn coupling_file_random(bytes in random_input()) {
        check_coupling(&bytes)?;
    }

    /// Coupling file, (b): mutations of the full valid file.
    #[test]
    fn coupling_file_mutated(bytes in mutated(vec![coupling_text().into_bytes()], TOML_TOKENS, false)) {
        check_coupling(&bytes)?;
    }

    /// Coupling file, (c): every key, values of random types.
    #[test]
    fn coupling_file_wrong_types(bytes in wrong_types(COUPLING_KEYS)) {
        check_coupling(&bytes)?;
    }

    /// Scene file, (a).
    #[test]
    fn scene_file_random(bytes in random_input()) {
        check_scene(&bytes)?;
    }

    /// Scene file, (b).
    #[test]
    fn scene_file_mutated(bytes in mutated(vec![scene_text().into_bytes()], TOML_TOKENS, false)) {
        check_scene(&bytes)?;
    }

    /// Scene file, (c).
    #[test]
    fn scene_file_wrong_types(bytes in wrong_types(SCENE_KEYS)) {
        check_scene(&bytes)?;
    }

    /// Particle CSV, (a).
    #[test]
    fn particles_csv_random(bytes in random_input()) {
        check_particles("particles.csv", &bytes)?;
    }

    /// Particle CSV, (b): both valid files (with h_dip and comments; columns reordered, CRLF).
    #[test]
    fn particles_csv_mutated(
        bytes in mutated(vec![PARTICLES_CSV.into(), PARTICLES_CSV_PLAIN.into()], CSV_TOKENS, false)
    ) {
        check_particles("particles.csv", &bytes)?;
    }

    /// Particle .npy, (a) (random bytes, and CSV-like text, under a .npy name).
    #[test]
    fn particles_npy_random(bytes in random_input()) {
        check_particles("particles.npy", &bytes)?;
    }

    /// Particle .npy, (b): C and Fortran order files, header and data mutated.
    #[test]
    fn particles_npy_mutated(bytes in mutated(particles_npy(), NPY_TOKENS, true)) {
        check_particles("particles.NPY", &bytes)?;
    }

    /// Target CSV, (a).
    #[test]
    fn targets_csv_random(bytes in random_input()) {
        check_targets("targets.csv", &bytes)?;
    }

    /// Target CSV, (b).
    #[test]
    fn targets_csv_mutated(bytes in mutated(vec![TARGETS_CSV.into()], CSV_TOKENS, false)) {
        check_targets("targets.csv", &bytes)?;
    }

    /// Target .npy, (a).
    #[test]
    fn targets_npy_random(bytes in random_input()) {
        check_targets("targets.npy", &bytes)?;
    }

    /// Target .npy, (b).
    #[test]
    fn targets_npy_mutated(bytes in mutated(targets_npy(), NPY_TOKENS, true)) {
        check_targets("targets.npy", &bytes)?;
    }

    /// Restart state, (a).
    #[test]
    fn state_random(bytes in random_input()) {
        check_state(&bytes)?;
    }

    /// Restart state, (b).
    #[test]
    fn state_mutated(bytes in mutated(vec![state_text().into_bytes()], TOML_TOKENS, false)) {
        check_state(&bytes)?;
    }

    /// Restart state, (c).
    #[test]
    fn state_wrong_types(bytes in wrong_types(STATE_KEYS)) {
        check_state(&bytes)?;
    }
}
