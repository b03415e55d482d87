//! Generates bindings to Ipopt's C interface (`IpStdCInterface.h`) with bindgen and links
//! the system `libipopt` found through pkg-config. Never touches the network.

use std::env;
use std::panic;
use std::path::{Path, PathBuf};

/// The one line every failure of this script ends with.
const INSTALL_HINT: &str = "install Debian packages `coinor-libipopt-dev libclang-dev pkg-config`";

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-changed=wrapper.h");
    // clang-sys reads these when it loads libclang at run time of this script.
    println!("cargo:rerun-if-env-changed=LIBCLANG_PATH");
    println!("cargo:rerun-if-env-changed=BINDGEN_EXTRA_CLANG_ARGS");

    let ipopt = pkg_config::Config::new()
        // Only `ipopt` itself is linked: the private libraries that `ipopt.pc` lists
        // (lapack, blas, mumps, gfortran) come in through libipopt.so's own dependencies,
        // and linking them directly fails without libblas-dev/liblapack-dev.
        .cargo_metadata(false)
        .env_metadata(true)
        .probe("ipopt")
        .unwrap_or_else(|err| fail(&format!("pkg-config cannot find ipopt: {err}")));

    for dir in &ipopt.link_paths {
        println!("cargo:rustc-link-search=native={}", dir.display());
    }
    println!("cargo:rustc-link-lib=dylib=ipopt");

    let include_dirs = &ipopt.include_paths;
    // Lets dependents with their own build script find the headers (DEP_IPOPT_INCLUDE).
    if let Some(first) = include_dirs.first() {
        println!("cargo:include={}", first.display());
    }

    let builder = bindgen::Builder::default()
        .header("wrapper.h")
        .clang_args(
            include_dirs
                .iter()
                .map(|dir| format!("-I{}", dir.display())),
        )
        .clang_args(ipopt.defines.iter().map(|(name, value)| match value {
            Some(value) => format!("-D{name}={value}"),
            None => format!("-D{name}"),
        }))
        .allowlist_file(r".*[/\\]IpStdCInterface\.h")
        .allowlist_file(r".*[/\\]IpReturnCodes_inc\.h")
        .allowlist_var("IPOPT_VERSION.*")
        .generate_cstr(true)
        .layout_tests(false)
        .formatter(bindgen::Formatter::None)
        // Emits `rerun-if-changed` for every header that wrapper.h pulls in.
        .parse_callbacks(Box::new(bindgen::CargoCallbacks::new()));

    let bindings = generate_quietly(builder);
    let out = PathBuf::from(env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    write_bindings(&bindings, &out.join("bindings.rs"));
}

/// Runs bindgen, turning its panic (libclang not found) into our install hint.
fn generate_quietly(builder: bindgen::Builder) -> bindgen::Bindings {
    let previous_hook = panic::take_hook();
    panic::set_hook(Box::new(|_| {}));
    let outcome = panic::catch_unwind(panic::AssertUnwindSafe(|| builder.generate()));
    panic::set_hook(previous_hook);
    match outcome {
        Ok(Ok(bindings)) => bindings,
        Ok(Err(err)) => fail(&format!("bindgen failed on IpStdCInterface.h: {err}")),
        Err(payload) => {
            let cause = payload
                .downcast_ref::<String>()
                .map(String::as_str)
                .or_else(|| payload.downcast_ref::<&str>().copied())
                .unwrap_or("bindgen panicked");
            fail(&format!(
                "bindgen cannot run (is libclang installed?): {cause}"
            ))
        }
    }
}

fn write_bindings(bindings: &bindgen::Bindings, path: &Path) {
    bindings
        .write_to_file(path)
        .unwrap_or_else(|err| panic!("cannot write {}: {err}", path.display()));
}

fn fail(reason: &str) -> ! {
    panic!("\n\nipopt-sys: {reason}\n{INSTALL_HINT}\n\n");
}
