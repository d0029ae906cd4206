#!/usr/bin/env bash
# The whole test suite, including its system set-up: installs what the tests need on a fresh
# Debian machine, then runs the format check, clippy and every test.
set -euo pipefail
cd "$(dirname "$0")/.."

# System packages: Mesa's software Vulkan driver (llvmpipe) for the GPU backend's tests.
need=()
for pkg in mesa-vulkan-drivers libvulkan1; do
    dpkg -s "$pkg" >/dev/null 2>&1 || need+=("$pkg")
done
if [ "${#need[@]}" -gt 0 ]; then
    SUDO=""
    [ "$(id -u)" -ne 0 ] && SUDO="sudo"
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${need[@]}"
fi

cargo fmt --check
cargo clippy --all-targets --locked -- -D warnings

# Every test binary, as `cargo test` runs them, but several at a time (one per core, at most
# four): most binaries are single-threaded, so running them one by one leaves cores idle. The
# longest run first; each binary's output is printed whole when it ends, and any failure fails
# the script. Set DELTASPH_TEST_JOBS=1 to run them one by one.
cargo test --locked --no-run
# The test harnesses only: the artifacts built with the test profile flag (not the CLI binary
# the integration tests call).
mapfile -t bins < <(cargo test --locked --no-run --message-format=json 2>/dev/null |
    grep '"profile":{[^}]*"test":true' | grep -o '"executable":"[^"]*"' |
    sed 's/"executable":"\(.*\)"/\1/')
longest=(solver_spheric10_sloshing solver_reference_dambreak solver_sloshing_mode
    solver_accinput solver_hydrostatic solver_shifting_adv gpu_vs_cpu)
ordered=()
for name in "${longest[@]}"; do
    for b in "${bins[@]}"; do
        [[ "$(basename "$b")" == "$name"-* ]] && ordered+=("$b")
    done
done
for b in "${bins[@]}"; do
    [[ " ${ordered[*]} " == *" $b "* ]] || ordered+=("$b")
done
jobs="${DELTASPH_TEST_JOBS:-$(nproc)}"
if [ "$jobs" -gt 4 ]; then jobs=4; fi
echo "running ${#ordered[@]} test binaries, $jobs at a time"
printf '%s\0' "${ordered[@]}" | xargs -0 -P "$jobs" -I{} bash -c '
    log=$(mktemp)
    if "$1" >"$log" 2>&1; then status=0; else status=1; fi
    echo "     Running $(basename "$1")"; cat "$log"; rm -f "$log"
    [ "$status" -eq 0 ] || echo "FAILED: $(basename "$1")"
    exit "$status"' _ {}
cargo test --locked --doc
