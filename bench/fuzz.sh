#!/usr/bin/env bash
# libFuzzer on the dictionary reader and the particle-file (VTU) reader, with AddressSanitizer and UBSan.
#   bench/fuzz.sh [SECONDS_PER_TARGET=600] [TARGETS="fuzzDictionary fuzzVtu"]
# Builds build-fuzz with clang (installs clang, libomp-dev and libclang-rt-dev as root when missing), runs each
# target from its committed corpus (tests/fuzz/corpus/<name>), merges what it found back into a minimal corpus,
# and leaves crash inputs in bench/results/fuzz/. Not part of ctest or CI: run it by hand.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
seconds="${1:-600}"
targets="${2:-fuzzDictionary fuzzVtu}"
need=()
command -v clang++ > /dev/null || need+=(clang)
dpkg-query -W -f='${Status}' libomp-dev 2>/dev/null | grep -q "install ok installed" || need+=(libomp-dev)
dpkg-query -W -f='${Status}' libclang-rt-dev 2>/dev/null | grep -q "install ok installed" || need+=(libclang-rt-dev)
if [ ${#need[@]} -gt 0 ]; then
  if [ "$(id -u)" -eq 0 ]; then DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${need[@]}" > /tmp/mmps-apt-fuzz.log
  else echo "fuzz.sh: install ${need[*]} (sudo apt-get install ${need[*]})" >&2; exit 1; fi
fi
"$root/etc/installDependencies"
build="$root/build-fuzz"
CC=clang CXX=clang++ cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMMPS_FUZZ=ON > /dev/null
cmake --build "$build" -j "$(nproc)" --target $targets
results="$root/bench/results/fuzz"; mkdir -p "$results"
for t in $targets; do
  name="${t#fuzz}"; name="$(echo "${name:0:1}" | tr A-Z a-z)${name:1}"
  corpus="$root/tests/fuzz/corpus/$name"; found="$(mktemp -d)"
  echo "== $t: $seconds s from $(ls "$corpus" | wc -l) seeds"
  # VTK's XML reader leaks a few arrays on some malformed files (inside libvtkIOXML, not in mmps): leak checks
  # are off for the VTU target so that the fuzzer goes on looking for crashes.
  extra=(); asan=""; [ "$t" = fuzzVtu ] && extra=(-detect_leaks=0) && asan="detect_leaks=0"
  set +e
  ASAN_OPTIONS="$asan" "$build/bin/$t" "$found" "$corpus" "${extra[@]}" -max_total_time="$seconds" -max_len=65536 -timeout=20 -rss_limit_mb=4096 \
     -artifact_prefix="$results/$t-" -print_final_stats=1 2>&1 | tail -n 25 | tee "$results/$t.log"
  rc=${PIPESTATUS[0]}
  set -e
  # Keep a minimal corpus: the seeds plus what the run found, merged by coverage.
  merged="$(mktemp -d)"
  "$build/bin/$t" -merge=1 "$merged" "$corpus" "$found" > /dev/null 2>&1 || true
  if [ "$(ls "$merged" | wc -l)" -gt 0 ]; then
    find "$corpus" -type f -name '[0-9a-f]*' -regextype posix-extended -regex '.*/[0-9a-f]{40}' -delete
    for f in "$merged"/*; do [ -e "$corpus/$(basename "$f")" ] || cp "$f" "$corpus/"; done
  fi
  rm -rf "$found" "$merged"
  echo "== $t: exit $rc, corpus now $(ls "$corpus" | wc -l) files; crash inputs (if any): $(ls "$results" | grep -c "^$t-" || true)"
done
