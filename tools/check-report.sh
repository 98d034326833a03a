#!/usr/bin/env bash
# Browser check of `trackride report` (called by .ci/run).
#
# Builds the release binary and the check program, writes the report on the
# defaults (with the SYNTHETIC example measurement set, for section 11) into a
# temporary folder, and renders it in headless Chromium
# (Debian package `chromium`, installed here when missing):
#   1. `check_report probe` checks the HTML statically (every <svg> has an id
#      and drawing elements; no scripts, fonts, images or other resources
#      from outside) and writes a copy with a small script that records the
#      page height and the box of every plot;
#   2. `chromium --dump-dom` runs that copy and prints the boxes;
#   3. `chromium --screenshot` renders the real report (no scripts) to a PNG
#      as tall as the page;
#   4. `check_report verify` fails when the PNG is blank, when a plot's box
#      has no drawn pixels, or when the browser logged an error about the page
#      (console messages, failed loads, ERROR lines other than the machine's
#      known D-Bus/GPU noise; see HARMLESS in the check program).
# Set CHECK_REPORT_KEEP=DIR to keep the screenshot and logs there.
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

echo "== trackride report"
start=$(date +%s%N)
# With the SYNTHETIC example set, so the "Experiment vs simulation" section is checked too.
./target/release/trackride report --measured examples/measured-bmp2-synthetic --out "$work/report"
end=$(date +%s%N)
echo "report written in $(( (end - start) / 1000000 )) ms"

check=./target/release/examples/check_report
"$check" probe "$work/report/report.html" "$work/probe.html"

# The probe's own profile folder; the flags keep Chromium off the network
# (this machine has none) and out of first-run and sync machinery.
chrome() {
  chromium --headless --no-sandbox --disable-gpu --no-first-run \
    --disable-background-networking --disable-component-update --disable-sync \
    --hide-scrollbars --user-data-dir="$profile" \
    --enable-logging=stderr --v=0 "$@"
}

echo "== layout (chromium --dump-dom of the probe copy)"
chrome --window-size=1400,1000 --dump-dom "file://$work/probe.html" \
  > "$work/probe-dom.html" 2> "$work/probe.log"
height=$("$check" height "$work/probe-dom.html")
echo "page height ${height} px"

echo "== screenshot (chromium --screenshot, 1400 × $((height + 40)) px)"
chrome --window-size=1400,$((height + 40)) --screenshot="$work/report.png" \
  "file://$work/report/report.html" > "$work/shot.out" 2> "$work/shot.log"

"$check" verify "$work/report/report.html" "$work/probe-dom.html" "$work/report.png" \
  "$work/probe.log" "$work/shot.log"

if [ -n "${CHECK_REPORT_KEEP:-}" ]; then
  mkdir -p "$CHECK_REPORT_KEEP"
  cp "$work/report.png" "$work/probe.log" "$work/shot.log" "$CHECK_REPORT_KEEP/"
  echo "kept the screenshot and logs in $CHECK_REPORT_KEEP"
fi
echo "report browser check: 1 passed, 0 failed"
