//! Every fuzz target on the inputs kept in the repository: the seeds (`fuzz/seeds/TARGET/`,
//! which must be read: a reader that refuses its own seeds fuzzes nothing), the crash
//! reproducers (`fuzz/regressions/TARGET/`, kept once fixed: each must now return, with an
//! error or without) and, when a fuzzing run has grown one here, a sample of the corpus
//! (`fuzz/corpus/TARGET/`). Stable `cargo test`: no nightly, no libFuzzer.

use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn files(dir: &Path) -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = std::fs::read_dir(dir)
        .into_iter()
        .flatten()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_file())
        .collect();
    out.sort();
    out
}

#[test]
fn every_target_has_seeds_and_reads_them() {
    for target in dhx_fuzzing::TARGETS {
        let seeds = files(&root().join("fuzz/seeds").join(target));
        assert!(!seeds.is_empty(), "{target}: no seeds");
        assert!(
            root()
                .join(format!("fuzz/fuzz_targets/{target}.rs"))
                .is_file(),
            "{target}: no fuzz target"
        );
        for seed in seeds {
            let data = std::fs::read(&seed).unwrap();
            // `*.refused.*` seeds are there to start the fuzzer on an error path
            let refused = seed.to_string_lossy().contains(".refused.");
            assert_eq!(
                dhx_fuzzing::run(target, &data),
                Some(!refused),
                "{target}: {}",
                seed.display()
            );
        }
    }
}

#[test]
fn saved_crashes_and_the_corpus_sample_return() {
    for target in dhx_fuzzing::TARGETS {
        let mut inputs = files(&root().join("fuzz/regressions").join(target));
        // a sample of a grown corpus: every 16th input
        inputs.extend(
            files(&root().join("fuzz/corpus").join(target))
                .into_iter()
                .step_by(16),
        );
        for input in inputs {
            let data = std::fs::read(&input).unwrap();
            assert!(
                dhx_fuzzing::run(target, &data).is_some(),
                "{}",
                input.display()
            );
        }
    }
}
