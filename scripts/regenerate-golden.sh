#!/bin/sh
# Rewrites the golden streams of the real captures (tests/data/real/golden/*.jsonl) from what the
# imud built in BUILD_DIR sends for them now. Review `git diff tests/data/real/golden` before
# committing: every changed line is a change in what a client receives.
#   scripts/regenerate-golden.sh [BUILD_DIR]      (default build/test-plain)
set -eu
build="${1:-build/test-plain}"
cmake --build "$build" --target imud imud_e2e_tests
IMUD_GOLDEN_REGENERATE=1 "$build/tests/e2e/imud_e2e_tests" --gtest_filter='GoldenE2e.*'
git -C "$(dirname "$0")/.." status --short tests/data/real/golden
