//! Generates the C++ side of the interface declared in src/bridge.rs (cxx) and compiles its
//! glue into the static library. The header the solvers include, vpm_bridge/src/bridge.rs.h,
//! and rust/cxx.h are linked by cxx-build under <target dir>/cxxbridge/, where
//! openfoam-bridge/solvers/build.mk looks for them.

fn main() {
    cxx_build::CFG.include_prefix = "vpm_bridge";
    // C++11, as OpenFOAM v1912 builds, with the warnings of solvers/build.mk (c++WARN).
    let mut build = cxx_build::bridge("src/bridge.rs");
    build.std("c++11").include("include");
    for flag in [
        "-Wall",
        "-Wextra",
        "-Wold-style-cast",
        "-Wnon-virtual-dtor",
        "-Wno-unused-parameter",
        "-Wno-invalid-offsetof",
        "-Wno-attributes",
        "-Wno-unknown-pragmas",
    ] {
        build.flag(flag);
    }
    build.compile("vpm_bridge_cxx");
    println!("cargo:rerun-if-changed=src/bridge.rs");
    println!("cargo:rerun-if-changed=include/vpmMeshSampler.H");
}
