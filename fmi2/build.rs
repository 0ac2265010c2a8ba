//! Compiles the variadic C logger of the conformance suite (feature `conformance` only): an
//! `fmi2CallbackLogger` is C-variadic, and stable Rust cannot define a variadic function.

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    #[cfg(feature = "conformance")]
    {
        println!("cargo:rerun-if-changed=src/conformance/logger.c");
        cc::Build::new()
            .file("src/conformance/logger.c")
            .warnings(true)
            .compile("conformance_logger_for_fmi2");
    }
}
