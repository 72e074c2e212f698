//! The experiment binaries embed Python through fif-colmap: give them an rpath to the
//! interpreter's own libpython (see crates/fif-colmap/build.rs).
fn main() {
    if let Some(dir) = pyo3_build_config::get().lib_dir() {
        println!("cargo:rustc-link-arg=-Wl,-rpath,{dir}");
    }
    println!("cargo:rerun-if-env-changed=PYO3_PYTHON");
}
