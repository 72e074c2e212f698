//! Gives this crate's binaries and tests an rpath to the interpreter's own libpython, so that
//! the embedded interpreter is the one the venv was made with (not the system's older one).
fn main() {
    if let Some(dir) = pyo3_build_config::get().lib_dir() {
        println!("cargo:rustc-link-arg=-Wl,-rpath,{dir}");
    }
    println!("cargo:rerun-if-env-changed=PYO3_PYTHON");
}
