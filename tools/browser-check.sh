# The steps the browser checks share (sourced by tools/check-report.sh and
# tools/check-study.sh; not run on its own).
#
# browser_check_setup installs Debian chromium when missing, builds
# trackride and the check program (the test build that tools/test makes, so
# after it nothing is compiled again), and makes the temporary folders
# $work (outputs, screenshots, logs) and $profile (Chromium's profile),
# removed on exit. check_page NAME HTML [REQUIRED-IDS] then checks one page:
#   1. `check_report probe` checks the HTML statically (every <svg> has an id
#      and drawing elements; no scripts, fonts, images or other resources
#      from outside; every section and chart named by REQUIRED-IDS is there)
#      and writes a copy with a small script that records the page height,
#      the box of every plot and every shown table's width beside its box's;
#   2. `chromium --dump-dom` runs that copy and prints the boxes;
#   3. `chromium --screenshot` renders the real page (no scripts) to a PNG as
#      tall as the page;
#   4. `check_report verify` fails when a table is wider than its box at
#      1400 px (columns cut off), when the PNG is blank, when a plot's box
#      has no drawn pixels, or when the browser logged an error about the
#      page (console messages, failed loads, ERROR lines other than the
#      machine's known D-Bus/GPU noise; see HARMLESS in the check program).
# keep_artifacts copies the screenshots and logs to $CHECK_REPORT_KEEP when set.

trackride=./target/debug/trackride
check=./target/debug/examples/check_report
passed=0

browser_check_setup() {
  if [ ! -x /usr/bin/chromium ]; then
    echo "== installing chromium (Debian package)"
    apt-get update
    DEBIAN_FRONTEND=noninteractive apt-get install -y chromium
  fi
  echo "== building trackride and the check program (test profile)"
  cargo test --workspace --locked --no-run --quiet
  work=$(mktemp -d)
  profile=$(mktemp -d)
  trap 'rm -rf "$work" "$profile"' EXIT
}

# The probe's own profile folder; the flags keep Chromium off the network
# (this machine has none) and out of first-run and sync machinery. The memory
# budget lets the compositor raster a page some 40,000 px tall in one
# screenshot (with the default it logs "tile memory limits exceeded" and
# leaves the bottom undrawn).
chrome() {
  chromium --headless --no-sandbox --disable-gpu --no-first-run \
    --disable-background-networking --disable-component-update --disable-sync \
    --force-gpu-mem-available-mb=4096 \
    --hide-scrollbars --user-data-dir="$profile" \
    --enable-logging=stderr --v=0 "$@"
}

check_page() {
  local name=$1 html=$2
  local require=()
  if [ -n "${3:-}" ]; then require=(--require "$3"); fi
  echo "== $name: static checks and layout probe (chromium --dump-dom)"
  "$check" probe "$html" "$work/$name-probe.html" "${require[@]}"
  chrome --window-size=1400,1000 --dump-dom "file://$work/$name-probe.html" \
    > "$work/$name-probe-dom.html" 2> "$work/$name-probe.log"
  local height
  height=$("$check" height "$work/$name-probe-dom.html")
  echo "page height ${height} px"
  echo "== $name: screenshot (chromium --screenshot, 1400 × $((height + 40)) px)"
  chrome --window-size=1400,$((height + 40)) --screenshot="$work/$name.png" \
    "file://$html" > "$work/$name-shot.out" 2> "$work/$name-shot.log"
  "$check" verify "$html" "$work/$name-probe-dom.html" "$work/$name.png" \
    "$work/$name-probe.log" "$work/$name-shot.log" "${require[@]}"
  passed=$((passed + 1))
}

keep_artifacts() {
  if [ -n "${CHECK_REPORT_KEEP:-}" ]; then
    mkdir -p "$CHECK_REPORT_KEEP"
    cp "$work"/*.png "$work"/*.log "$CHECK_REPORT_KEEP/"
    echo "kept the screenshots and logs in $CHECK_REPORT_KEEP"
  fi
}
