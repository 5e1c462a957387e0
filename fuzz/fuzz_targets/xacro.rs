#![no_main]
// the body is dhx_fuzzing::run("xacro", ...): see crates/fuzzing/src/lib.rs
libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let _ = dhx_fuzzing::run("xacro", data);
});
