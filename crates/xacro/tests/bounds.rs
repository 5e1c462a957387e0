//! The expansion recurses once per nested element and macro call: what a file can nest is
//! bounded below what a worker thread's stack holds (batch and the Python module expand on
//! threads of 2 MiB), and each bound is an error naming itself, never a crash.

use dhx_xacro::{NoFiles, XacroErrorKind, expand_with};
use std::path::Path;

/// Expands on a thread with a 2 MiB stack, as a rayon worker has.
fn expand_small_stack(text: String) -> Result<String, String> {
    std::thread::Builder::new()
        .stack_size(2 << 20)
        .spawn(move || {
            expand_with(&text, Path::new("deep.xacro"), &[], &NoFiles)
                .map(|e| e.text)
                .map_err(|e| e.to_string())
        })
        .unwrap()
        .join()
        .expect("no stack overflow")
}

fn robot(body: &str) -> String {
    format!("<robot name=\"r\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\">{body}</robot>")
}

#[test]
fn a_macro_recursing_to_the_bound_expands_and_past_it_is_named() {
    let counting = |n: usize| {
        robot(&format!(
            "<xacro:macro name=\"down\" params=\"n\"><xacro:if value=\"${{n > 0}}\"><link name=\"l${{n}}\"/><xacro:down n=\"${{n-1}}\"/></xacro:if></xacro:macro><xacro:down n=\"{n}\"/>"
        ))
    };
    let out = expand_small_stack(counting(900)).unwrap();
    assert_eq!(out.matches("<link ").count(), 900);
    let e = expand_small_stack(counting(5000)).unwrap_err();
    assert!(e.contains("nest deeper than 1000"), "{e}");
    assert!(
        e.contains("more macro calls") && e.lines().count() < 15,
        "{e}"
    );
}

#[test]
fn elements_nested_to_the_bound_expand_and_past_it_are_named() {
    let nested = |n: usize, tag: &str, attrs: &str| {
        let open: String = (0..n).map(|_| format!("<{tag}{attrs}>")).collect();
        let close: String = (0..n).map(|_| format!("</{tag}>")).collect();
        robot(&format!("{open}{close}"))
    };
    assert!(expand_small_stack(nested(500, "g", "")).is_ok());
    assert!(expand_small_stack(nested(500, "xacro:if", " value=\"1\"")).is_ok());
    let e = expand_small_stack(nested(5000, "g", "")).unwrap_err();
    assert!(e.contains("deeper than 512"), "{e}");
}

#[test]
fn each_error_names_its_kind() {
    let e = expand_with(
        &robot("<link name=\"${x}\"/>"),
        Path::new("a.xacro"),
        &[],
        &NoFiles,
    )
    .unwrap_err();
    assert!(matches!(e.kind, XacroErrorKind::Expression { .. }), "{e}");
    assert_eq!((e.file.as_path(), e.line), (Path::new("a.xacro"), 1));
}
