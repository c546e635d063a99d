//! Build script of the three FMU cdylibs (fmu-controller, fmu-plant, fmu-scenario): a release
//! build without debug info (the `release` profile) links the library with `--strip-all` (`-s`
//! alone is undone by the `--strip-debug` rustc adds after it), so that the
//! shipped Linux binaries carry no symbol table either (`strip = "debuginfo"` in the profile
//! leaves `.symtab`/`.strtab`, about a fifth of each `.so`; the MinGW DLLs drop theirs through
//! `.cargo/config.toml`). The exported `fmi2*` functions are dynamic symbols and stay.
//!
//! Builds with debug info (dev, `release-debug`) keep every symbol, and so does any build with
//! `UAM_FMU_KEEP_SYMBOLS=1` (profiling the release build: `scripts/bench_instructions.sh`).

fn main() {
    println!("cargo:rerun-if-changed=../fmu-build.rs");
    println!("cargo:rerun-if-env-changed=UAM_FMU_KEEP_SYMBOLS");
    let debug = std::env::var("DEBUG").is_ok_and(|d| d != "false" && d != "0");
    let keep = std::env::var("UAM_FMU_KEEP_SYMBOLS").is_ok_and(|v| !v.is_empty() && v != "0");
    let gnu_linker = std::env::var("CARGO_CFG_TARGET_OS").is_ok_and(|os| os == "linux");
    if !debug && !keep && gnu_linker {
        println!("cargo:rustc-cdylib-link-arg=-Wl,--strip-all");
    }
}
