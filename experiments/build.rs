//! With the `colmap` feature the COLMAP binaries embed Python through fif-colmap: give them an
//! rpath to the interpreter's own libpython (see crates/fif-colmap/build.rs). Without it nothing
//! here needs Python.
fn main() {
    #[cfg(feature = "colmap")]
    if let Some(dir) = pyo3_build_config::get().lib_dir() {
        println!("cargo:rustc-link-arg=-Wl,-rpath,{dir}");
    }
    println!("cargo:rerun-if-env-changed=PYO3_PYTHON");
}
