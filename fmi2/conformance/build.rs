//! Compiles the variadic C logger of the suite: an `fmi2CallbackLogger` is C-variadic, and
//! stable Rust cannot define a variadic function.

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-changed=src/logger.c");
    cc::Build::new()
        .file("src/logger.c")
        .warnings(true)
        .compile("conformance_logger_for_fmi2");
}
