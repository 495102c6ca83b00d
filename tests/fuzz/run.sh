#!/usr/bin/env bash
# A libFuzzer campaign on one fuzz target (tests/fuzz/README.md):
#   tests/fuzz/run.sh TARGET MINUTES [JOBS]
# Builds the libFuzzer build (clang-15, -DHGRID_FUZZ=ON) in build-fuzz/ of
# the checkout if needed, then fuzzes TARGET for MINUTES with JOBS worker
# processes (default 1) in libFuzzer's fork mode, which goes on after a crash
# (-ignore_crashes) so that one library crash does not end the campaign.
# Inputs it finds go to build-fuzz/campaign/TARGET/corpus, never into the
# committed seed corpus (tests/fuzz/corpus/TARGET, read as a second folder);
# crashes, timeouts and out-of-memory inputs are saved under
# build-fuzz/campaign/TARGET/crashes/ (printed at the end). The log is
# build-fuzz/campaign/TARGET/log.txt; its last status line gives executions,
# exec/s and coverage (cov: edges, ft: features). Environment: FUZZ_BUILD
# (another build folder), FUZZ_TIMEOUT (seconds an input may take, default
# 10), FUZZ_RSS_MB (default 2048), NICE (default 10).
set -euo pipefail

if [[ $# -lt 2 || $# -gt 3 ]]; then
  echo "usage: $0 TARGET MINUTES [JOBS]   (TARGET: fuzz_project, fuzz_rays, fuzz_mesh or fuzz_edits)" >&2
  exit 2
fi
target=$1 minutes=$2 jobs=${3:-1}
here=$(cd "$(dirname "$0")" && pwd)
source_dir=$(cd "$here/../.." && pwd)
build=${FUZZ_BUILD:-$source_dir/build-fuzz}
seeds=$here/corpus/$target
[[ -d $seeds ]] || { echo "$0: no seed corpus $seeds (unknown target '$target'?)" >&2; exit 2; }
[[ $minutes =~ ^[0-9]+$ && $minutes -gt 0 ]] || { echo "$0: MINUTES must be a positive integer, got '$minutes'" >&2; exit 2; }
[[ $jobs =~ ^[0-9]+$ && $jobs -gt 0 ]] || { echo "$0: JOBS must be a positive integer, got '$jobs'" >&2; exit 2; }

if [[ ! -f $build/CMakeCache.txt ]]; then
  cmake -S "$source_dir" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHGRID_FUZZ=ON \
    -DCMAKE_CXX_COMPILER=clang++-15 -DCMAKE_CXX_COMPILER_LAUNCHER=ccache
fi
nice -n "${NICE:-10}" cmake --build "$build" -j2 --target "$target"

campaign=$build/campaign/$target
mkdir -p "$campaign/corpus" "$campaign/crashes"
dict=()
[[ -f $here/$target.dict ]] && dict=(-dict="$here/$target.dict")
log=$campaign/log.txt
echo "fuzzing $target for $minutes min with $jobs job(s); log $log"
# ASan/UBSan reports end the input (fatal); libFuzzer saves it.
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1:allocator_may_return_null=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
set +e
nice -n "${NICE:-10}" "$build/tests/fuzz/$target" \
  -fork="$jobs" -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1 \
  -max_total_time=$((minutes * 60)) -timeout="${FUZZ_TIMEOUT:-10}" -rss_limit_mb="${FUZZ_RSS_MB:-2048}" \
  -max_len=65536 -print_final_stats=1 "${dict[@]}" \
  -artifact_prefix="$campaign/crashes/" "$campaign/corpus" "$seeds" >"$log" 2>&1
status=$?
set -e
echo "libFuzzer exit status $status"
echo "last status line:"
grep -E '^#[0-9]+' "$log" | tail -n 1 || true
grep -E 'stat::|DONE|INFO: exiting' "$log" | tail -n 8 || true
echo "corpus found: $(find "$campaign/corpus" -type f | wc -l) inputs in $campaign/corpus"
echo "crashes, timeouts, ooms saved: $(find "$campaign/crashes" -type f | wc -l) in $campaign/crashes"
find "$campaign/crashes" -type f -printf '  %f\n' | head -n 20
