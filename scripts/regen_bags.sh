#!/usr/bin/env bash
# Regenerates the sample recordings in bags/ with the current mats, from the decks in
# launch_configs/ and coarse print intervals (each file stays below 200 kB).
# tests/integration/record_bags.rs fails when the recording format changes and these were not regenerated:
# run this script, check `git diff --stat bags/`, and commit the new files with the change.
#
#   scripts/regen_bags.sh            # builds mats (debug) and rewrites bags/*.mcap
set -euo pipefail
cd "$(dirname "$0")/.."

cargo build --quiet --bin mats
mats="${CARGO_TARGET_DIR:-target}/debug/mats"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

# record NAME DECK [--set PATH=VALUE]...: runs DECK and records it into bags/NAME.mcap.
record() {
    local name="$1" deck="$2"
    shift 2
    "$mats" run "$deck" --out "$tmp/$name" --quiet --record "bags/$name.mcap" "$@"
    local size
    size=$(wc -c < "bags/$name.mcap")
    if [ "$size" -ge 200000 ]; then
        echo "bags/$name.mcap is $size bytes; keep samples below 200 kB (coarser print interval)" >&2
        exit 1
    fi
    echo "bags/$name.mcap: $size bytes"
}

# One day of LEO flight with J2, one phase: the smallest complete run.
record leo_j2 launch_configs/leo_j2.toml --set phase.10.print_interval_s=1800
# Re-entry through an exponential atmosphere with a jettison: three phases, drag, Mach, q.
record reentry_jettison launch_configs/reentry_jettison.toml \
    --set phase.10.print_interval_s=120 --set phase.30.print_interval_s=30
# 21 phases from a repeat series, Greenwich frame, a 1968 TT epoch.
record orbit_apsides launch_configs/orbit_apsides.toml --set phase.10.print_interval_s=3600
# A lockstep-guided ascent: guidance interrupts at the phase start and every 5 s answered by
# the deck's [[command]] entries; `mats rerun bags/guided_ascent.mcap` reproduces it exactly.
record guided_ascent launch_configs/guided_ascent.toml \
    --set phase.10.print_interval_s=5 --set phase.20.print_interval_s=20
