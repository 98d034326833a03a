#!/usr/bin/env bash
# Browser check of `trackride report` (called by .ci/run).
#
# Writes the report on the defaults (with the SYNTHETIC example measurement
# set, for section 11) into a temporary folder and renders it in headless
# Chromium with the steps of tools/browser-check.sh (static checks, layout
# probe, full-page screenshot, verification of every plot's pixels, of every
# table fitting its box at 1400 px, of the summary box and of the browser's
# log). Set CHECK_REPORT_KEEP=DIR to keep the screenshot and logs.
set -euo pipefail
cd "$(dirname "$0")/.."
source tools/browser-check.sh
browser_check_setup

echo "== trackride report"
start=$(date +%s%N)
# With the SYNTHETIC example set, so the "Experiment vs simulation" section is checked too.
"$trackride" report --measured examples/measured-bmp2-synthetic --out "$work/report"
end=$(date +%s%N)
echo "report written in $(( (end - start) / 1000000 )) ms"

# The summary box and one plot of each kind the report must draw.
check_page report "$work/report/report.html" \
  "summary,modes,comfort,experiment,plot-modes-table4,plot-mode-1,plot-mode-16,plot-sine-time-accel_seat,plot-sine-steady-accel_seat,plot-apg-psd-accel_seat,plot-frf_hull_cg_to_seat,plot-frf_road_to_hull_cg,plot-comfort-power,plot-ride-limit,plot-experiment-residual-seat,plot-experiment-scatter-seat"
keep_artifacts
echo "report browser check: $passed passed, 0 failed"
