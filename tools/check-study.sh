#!/usr/bin/env bash
# Browser check of a study's `study.html` (called by .ci/run after the
# report check).
#
# Builds the release binary and the check program, runs two small studies
# into a temporary folder and renders each page in headless Chromium
# (Debian package `chromium`, installed here when missing), with the same
# steps as tools/check-report.sh:
#   - a Latin-hypercube study: examples/studies/front-dampers.toml cut to 30
#     variants and 8 s on the class D road (Pareto front of 2 objectives, a
#     constraint, SRRC bars);
#   - the Sobol' study examples/studies/pitch-sobol.toml as committed
#     (three objectives, so three fronts of pairs, one of them maximised;
#     first-order and total indices with interval whiskers).
# For each page: `check_report probe` checks the HTML statically (every
# <svg> has an id and drawing elements; no scripts, fonts, images or other
# resources from outside; every section and chart named by --require is
# there), `chromium --dump-dom` of the probe copy gives the plot boxes,
# `chromium --screenshot` renders the real page, and `check_report verify`
# fails on a blank screenshot, an empty plot box or a browser error.
# Set CHECK_REPORT_KEEP=DIR to keep the screenshots and logs there.
set -euo pipefail
cd "$(dirname "$0")/.."

if [ ! -x /usr/bin/chromium ]; then
  echo "== installing chromium (Debian package)"
  apt-get update
  DEBIAN_FRONTEND=noninteractive apt-get install -y chromium
fi

echo "== building trackride and the check program (release)"
cargo build --release --locked -p trackride-cli --bin trackride --example check_report

work=$(mktemp -d)
profile=$(mktemp -d)
trap 'rm -rf "$work" "$profile"' EXIT

check=./target/release/examples/check_report

# The probe's own profile folder; the flags keep Chromium off the network
# (this machine has none) and out of first-run and sync machinery.
chrome() {
  chromium --headless --no-sandbox --disable-gpu --no-first-run \
    --disable-background-networking --disable-component-update --disable-sync \
    --hide-scrollbars --user-data-dir="$profile" \
    --enable-logging=stderr --v=0 "$@"
}

sections=setup,best,pareto,scatter,parallel,sensitivity,failed
passed=0

# check_page NAME DIR REQUIRED-IDS: the browser check of DIR/study.html.
check_page() {
  local name=$1 dir=$2 require=$3
  echo "== $name: static checks and layout probe"
  "$check" probe "$dir/study.html" "$work/$name-probe.html" --require "$require"
  chrome --window-size=1400,1000 --dump-dom "file://$work/$name-probe.html" \
    > "$work/$name-probe-dom.html" 2> "$work/$name-probe.log"
  local height
  height=$("$check" height "$work/$name-probe-dom.html")
  echo "page height ${height} px"
  echo "== $name: screenshot (chromium --screenshot, 1400 × $((height + 40)) px)"
  chrome --window-size=1400,$((height + 40)) --screenshot="$work/$name.png" \
    "file://$dir/study.html" > "$work/$name-shot.out" 2> "$work/$name-shot.log"
  "$check" verify "$dir/study.html" "$work/$name-probe-dom.html" "$work/$name.png" \
    "$work/$name-probe.log" "$work/$name-shot.log" --require "$require"
  passed=$((passed + 1))
}

echo "== trackride study: Latin hypercube, 30 variants"
sed -e 's/^samples = 200$/samples = 30/' -e 's/^duration_s = 60$/duration_s = 8/' \
  examples/studies/front-dampers.toml > "$work/lhs.toml"
grep -q '^samples = 30$' "$work/lhs.toml" || { echo "the example study changed: cannot cut it to 30 variants"; exit 1; }
./target/release/trackride study "$work/lhs.toml" --out "$work/lhs" > "$work/lhs.out"
check_page lhs "$work/lhs" \
  "$sections,plot-pareto-1-2,plot-scatter-c1-p1,plot-scatter-c3-p2,plot-parallel,plot-sensitivity-1"

echo "== trackride study: Sobol' (examples/studies/pitch-sobol.toml)"
./target/release/trackride study examples/studies/pitch-sobol.toml --out "$work/sobol" > "$work/sobol.out"
check_page sobol "$work/sobol" \
  "$sections,plot-pareto-1-2,plot-pareto-1-3,plot-pareto-2-3,plot-scatter-c4-p3,plot-parallel,plot-sensitivity-1,plot-sensitivity-4"

if [ -n "${CHECK_REPORT_KEEP:-}" ]; then
  mkdir -p "$CHECK_REPORT_KEEP"
  cp "$work"/*.png "$work"/*.log "$CHECK_REPORT_KEEP/"
  echo "kept the screenshots and logs in $CHECK_REPORT_KEEP"
fi
echo "study browser check: $passed passed, 0 failed"
