#!/usr/bin/env bash
# Every fuzz target for a few seconds each (default 10; FUZZ_SECONDS overrides), where a
# nightly toolchain is installed (cargo fuzz needs one). A crash, a timeout over 10 s or an
# allocation over 2 GB fails; a machine without nightly, or a nightly that cannot build the
# targets, is reported and skipped (the stable replay test in crates/fuzzing runs anyway).
set -uo pipefail
cd "$(dirname "$0")/.."
seconds="${FUZZ_SECONDS:-10}"
# the nightly build with its sanitizer is a build of its own: kept outside the checkout, so
# a clean checkout on the same machine does not build it again
tdir="${DHX_FUZZ_TARGET_DIR:-$HOME/.cache/dhx/fuzz-target}"
if ! rustup run nightly rustc --version >/dev/null 2>&1; then
  echo "fuzz: no nightly toolchain here: skipped"
  exit 0
fi
if ! cargo fuzz --version >/dev/null 2>&1; then
  cargo install cargo-fuzz --locked --quiet || { echo "fuzz: cannot install cargo-fuzz: skipped"; exit 0; }
fi
if ! (cd fuzz && cargo +nightly fuzz build -O --target-dir "$tdir" >/tmp/dhx-fuzz-build.log 2>&1); then
  tail -20 /tmp/dhx-fuzz-build.log
  echo "fuzz: the targets do not build on this nightly: skipped"
  exit 0
fi
failed=0
for target in $(sed -n 's/^name = "\(.*\)"$/\1/p' fuzz/Cargo.toml | grep -v '^dhx-fuzz$'); do
  mkdir -p "fuzz/corpus/$target"
  log="target/fuzz-$target.log"
  if (cd fuzz && cargo +nightly fuzz run -O --target-dir "$tdir" "$target" "corpus/$target" "seeds/$target" -- \
      -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 -max_len=65536) >"$log" 2>&1; then
    echo "fuzz: $target: $(grep -o 'Done [0-9]* runs in [0-9]* second(s)' "$log" | tail -1)"
  else
    echo "fuzz: $target FAILED (the input is under fuzz/artifacts/$target/):"
    grep -E 'panicked|SUMMARY|ERROR' "$log" | head -5
    failed=1
  fi
done
exit "$failed"
