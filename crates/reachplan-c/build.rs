//! Gives the shared library an ELF soname (`libreachplan.so`), so that programs linked against
//! it record that name and find it through their rpath or the loader's path after installation.

fn main() {
    let os = std::env::var("CARGO_CFG_TARGET_OS").unwrap_or_default();
    if os == "linux" || os == "android" || os.ends_with("bsd") {
        println!("cargo:rustc-cdylib-link-arg=-Wl,-soname,libreachplan.so");
    }
    println!("cargo:rerun-if-changed=build.rs");
}
