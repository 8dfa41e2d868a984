//! include/reachplan.h is exactly what cbindgen generates from the sources today.

use std::path::Path;

#[test]
fn committed_header_is_what_cbindgen_generates() {
    let crate_dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let config = cbindgen::Config::from_file(crate_dir.join("cbindgen.toml")).expect("cbindgen.toml");
    let bindings = cbindgen::Builder::new().with_crate(crate_dir).with_config(config).generate().expect("cbindgen parses the crate");
    let mut generated = Vec::new();
    bindings.write(&mut generated);
    let committed = std::fs::read(crate_dir.join("include/reachplan.h")).unwrap_or_default();
    if generated != committed {
        let fresh = Path::new(env!("CARGO_TARGET_TMPDIR")).join("reachplan.h");
        std::fs::write(&fresh, &generated).expect("write the generated header into target/");
        panic!(
            "include/reachplan.h is not what cbindgen generates from the sources; review and copy the generated one:\n    cp {} {}",
            fresh.display(),
            crate_dir.join("include/reachplan.h").display()
        );
    }
}
