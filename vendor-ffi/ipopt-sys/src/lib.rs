//! Raw bindings to Ipopt's C interface (`IpStdCInterface.h`) as Debian's
//! `coinor-libipopt-dev` ships it (Ipopt 3.11), plus the `IPOPT_VERSION` macros.
//!
//! This crate owns only the generated declarations and the link line (`-lipopt`); it adds
//! no safety. Use the `gaitopt-ipopt` crate for a safe solver API. The bindings are
//! generated at build time by bindgen from the system headers found through pkg-config,
//! limited to the C interface's functions and types.

#![allow(non_upper_case_globals, non_camel_case_types, non_snake_case)]
#![allow(missing_docs, clippy::all)]

include!(concat!(env!("OUT_DIR"), "/bindings.rs"));
