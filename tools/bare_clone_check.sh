#!/usr/bin/env bash
# The repository stands alone: clone the committed HEAD into an empty temporary folder (nothing
# beside it), build the release crate there with its own target folder, and run the CLI's L-box
# smoke run (2D, 25 mm, mix 60C). Run by .ci/run before `make test`, and by `make bare-clone`.
# It checks what is committed: uncommitted changes are not in the clone.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d "${TMPDIR:-/tmp}/scc-bare.XXXXXX")
trap 'rm -rf "$work"' EXIT
git clone --quiet --no-local "$repo" "$work/libscc"
cd "$work/libscc"
if [ "$(ls -A ..)" != "libscc" ]; then
	echo "bare-clone: $work holds more than the clone" >&2
	exit 1
fi
start=$SECONDS
cargo build --release --locked --quiet
echo "bare-clone: cargo build --release in $((SECONDS - start)) s"
start=$SECONDS
out=$(./target/release/scc --json lbox run --mix 60C --dim 2 --spacing 25mm --end-time 1s)
echo "bare-clone: 2D 60C L-box smoke run in $((SECONDS - start)) s"
printf '%s\n' "$out" | python3 -c '
import json, sys
r = json.load(sys.stdin)
front, t200 = r["result"]["flow_front"], r["result"]["t200"]
assert r["mix"] == "60C" and r["particles"] > 50, r
assert 0.2 < front < 0.8, f"the front after 1 s at {front} m is not in the channel"
assert 0 < t200 < 1, f"t200 {t200} s not reached within 1 s"
n = r["particles"]
print(f"bare-clone: {n} particles, front {1e3 * front:.0f} mm and t200 {t200:.2f} s after 1 s: ok")
'
