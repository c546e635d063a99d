//! Compiles the variadic C logger used by the integration tests (Rust cannot define a C
//! variadic function on stable) and links it into the test binaries only, never into the FMU.

fn main() {
    let source = "tests/c/test_logger.c";
    println!("cargo:rerun-if-changed={source}");
    let objects = cc::Build::new()
        .file(source)
        .warnings(true)
        .extra_warnings(true)
        .warnings_into_errors(true)
        .cargo_metadata(false)
        .compile_intermediates();
    for object in objects {
        println!("cargo:rustc-link-arg-tests={}", object.display());
    }
}
