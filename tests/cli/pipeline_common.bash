# What the pipeline tests share (sourced): the source tree and tools (root, bindir), a
# scratch folder removed on exit (work), the failure count (failures, fail) and the report
# check (check_summary).
set -u
root="${PDCGM_SOURCE_DIR:?PDCGM_SOURCE_DIR must point at the source tree}"
bindir="$(cd "${PDCGM_BIN:?PDCGM_BIN must point at the built tools}" && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# check_summary REPORT_DIR [CGM_UCS_MIN_PA]: summary.csv with one row per sample (three
# schemes and the cylinder), the report's PNGs, finite positive UCS and E; with
# CGM_UCS_MIN_PA, every cemented sample's UCS at least that (a sample whose platen does not
# reach its skeleton shows as a UCS of kPa).
check_summary() {
  local rep="$1" ucs_min="${2:-0}"
  [ -f "$rep/summary.csv" ] || { fail "no $rep/summary.csv"; return; }
  for png in stress_strain ucs_vs_cement modulus_vs_cement; do
    [ -s "$rep/$png.png" ] || fail "no $png.png in the report"
  done
  local rows
  rows="$(($(wc -l < "$rep/summary.csv") - 1))"
  [ "$rows" -eq 4 ] || fail "summary.csv has $rows rows, expected 4"
  awk -F, -v ucs_min="$ucs_min" 'NR == 1 { for (i = 1; i <= NF; ++i) col[$i] = i; next }
    { u = $col["ucs_pa"]; e = $col["youngs_modulus_pa"];
      if (!(u + 0 > 0) || !(e + 0 > 0) || u ~ /nan|inf/ || e ~ /nan|inf/) {
        print "FAIL: " $1 ": UCS " u ", E " e; bad = 1 }
      else if ($col["scheme"] != "none" && u + 0 < ucs_min + 0) {
        print "FAIL: " $1 ": UCS " u " Pa below " ucs_min " Pa: does the platen reach the skeleton?"; bad = 1 } }
    END { exit bad }' "$rep/summary.csv" || failures=$((failures + 1))
}

# check_cylinders CYLINDER_REPORT_DIR: the calibration cylinders rerun from the committed
# calibration of their resolution reach the measured UCS (paper §3: pure cement 85 MPa,
# granite 150 MPa) within ±2 MPa: the calibration stops within ±1 MPa, and a rerun of the
# same file is deterministic, so more than that means the calibration no longer holds (the
# solver or the point set changed since it was made: recalibrate, pipelines/calibrate.sh).
# Their E (platen strain, 0.4–0.6 σc) is the material's (paper Tables 1–2: 20 and 55 GPa)
# within 3 % (issue 18): the affine surface correction's +0.2 % at the pipelines' 3.3 mm and
# −1.8 % at the smoke's 2 mm (plain LPS: +8 %).
check_cylinders() {
  local rep="$1"
  [ -f "$rep/summary.csv" ] || { fail "no $rep/summary.csv"; return; }
  awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) col[$i] = i; next }
    { n = $1; sub(/.*\//, "", n); sub(/\.h5$/, "", n); u = $col["ucs_pa"] / 1e6; e = $col["youngs_modulus_pa"] / 1e9;
      want = n == "pure-cement" ? 85 : n == "granite" ? 150 : -1;
      e_want = n == "pure-cement" ? 20 : 55;
      if (want < 0) { print "FAIL: unexpected cylinder " $1; bad = 1; next }
      seen[n] = 1;
      if (u < want - 2 || u > want + 2) {
        printf "FAIL: %s: UCS %.2f MPa, calibrated to %g ± 2 MPa\n", n, u, want; bad = 1 }
      else printf "%s: UCS %.2f MPa (calibrated to %g ± 2)\n", n, u, want
      if (e < 0.97 * e_want || e > 1.03 * e_want) {
        printf "FAIL: %s: E %.3f GPa, the material has %g GPa (± 3 %%)\n", n, e, e_want; bad = 1 }
      else printf "%s: E %.3f GPa (the material: %g ± 3 %%)\n", n, e, e_want }
    END { if (!seen["pure-cement"] || !seen["granite"]) { print "FAIL: a cylinder is missing"; bad = 1 }
          exit bad }' "$rep/summary.csv" || failures=$((failures + 1))
}

# check_rock_fraction SAMPLES_DIR LO HI: every SAMPLES_DIR/*/*/seed*/sample.h5 holds rock
# between LO and HI by volume (/sample@rock_fraction, cement's exact volumes of the cut rocks),
# and there is at least one.
check_rock_fraction() {
  local dir="$1" lo="$2" hi="$3" n=0 f phi
  for f in "$dir"/*/*/seed*/sample.h5; do
    [ -f "$f" ] || continue
    n=$((n + 1))
    phi="$(h5dump -a /sample/rock_fraction "$f" 2>/dev/null | sed -n 's/.*(0): *//p')"
    echo "rock fraction ${f#"$dir"/}: ${phi:-missing}"
    awk -v p="$phi" -v lo="$lo" -v hi="$hi" 'BEGIN { exit !(p != "" && p + 0 >= lo + 0 && p + 0 <= hi + 0) }' ||
      fail "${f#"$dir"/}: rock fraction ${phi:-missing} outside $lo..$hi (the paper's samples: 0.48-0.52; docs/cement.md, \"Cut window\")"
  done
  [ "$n" -gt 0 ] || fail "no sample.h5 under $dir"
}

# --- the committed quickstart (data/reference/pipeline-quickstart.csv, issue 20 item 7) -----
# The README's quickstart takes ≈ 10 min of CPU, most of it pdsolve on its three samples: CI
# (pipeline_quickstart.sh) remakes its packing, samples and calibration cylinders and checks
# the samples against this file; pipeline_quickstart_reference.sh (label `reference`) remakes
# the whole run and checks its UCS and E too.
quickstart_reference="$root/data/reference/pipeline-quickstart.csv"

# h5_attr FILE OBJECT ATTRIBUTE: a scalar attribute's value as h5dump prints it (17 digits).
h5_attr() { h5dump -m %.17g -a "$2/$3" "$1" 2>/dev/null | sed -n 's/.*(0): *//p'; }

# sample_rows SAMPLES_DIR: `key,value` rows of every SAMPLES_DIR/SCHEME/FRACTION/seed1/sample.h5:
# its point count and /sample's rock, achieved cement and void fractions (cement's exact volumes).
sample_rows() {
  local dir="$1" f key
  for f in "$dir"/*/*/seed1/sample.h5; do
    [ -f "$f" ] || continue
    key="${f#"$dir"/}"
    key="${key%/seed1/sample.h5}"
    echo "$key.points,$(h5dump -H -d /points/volume "$f" 2>/dev/null | sed -n 's/.*SIMPLE { ( \([0-9]*\) ).*/\1/p')"
    for a in rock_fraction cement_fraction void_fraction; do echo "$key.$a,$(h5_attr "$f" /sample "$a")"; done
  done
}

# result_rows SUMMARY_CSV: `key,value` rows of UCS, E and the strain at the peak of every
# sample of a report's summary.csv (keys SCHEME/FRACTION.ucs_pa, …; the cylinder as `cylinder`).
result_rows() {
  awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) col[$i] = i; next }
    { k = $1; if (k ~ /pure-cement\.h5$/) k = "cylinder"; else { sub(/.*samples\//, "", k); sub(/\/seed1\/result\.h5$/, "", k) }
      print k ".ucs_pa," $col["ucs_pa"]; print k ".youngs_modulus_pa," $col["youngs_modulus_pa"]
      print k ".strain_at_peak," $col["strain_at_peak"] }' "$1"
}

# compare_reference FILE KEYS TOLERANCES < ROWS: each `key,value` row against FILE's value of
# the key, within the tolerance of the first entry of TOLERANCES ("suffix=abs:X" or
# "suffix=rel:X", space-separated; none: identical) whose suffix the key ends with. KEYS: an awk
# regex of FILE's keys this run must give (the others are another run's). Prints one line per
# row; a failure per row outside or not in FILE, and per selected key of FILE no row gave.
compare_reference() {
  local file="$1" keys="$2" tolerances="$3"
  [ -f "$file" ] || { fail "no committed reference $file"; return; }
  awk -F, -v tol="$tolerances" -v file="$file" -v keys="$keys" '
    FNR == NR { if ($0 !~ /^#/ && $1 != "key" && $1 ~ keys) want[$1] = $2; next }
    { k = $1; v = $2; seen[k] = 1
      if (!(k in want)) { print "FAIL: " k " = " v " is not in " file; bad = 1; next }
      w = want[k]; kind = "exact"; lim = 0
      n = split(tol, t, " ")
      for (i = 1; i <= n; ++i) { split(t[i], p, "="); if (substr(k, length(k) - length(p[1]) + 1) == p[1]) {
        split(p[2], q, ":"); kind = q[1]; lim = q[2]; break } }
      d = v - w; if (d < 0) d = -d
      if (kind == "rel") { r = w != 0 ? d / (w < 0 ? -w : w) : d; ok = r <= lim } else ok = d <= lim
      same = v "" == w ""
      printf "%s %s: %s, committed %s%s\n", ok ? "ok  " : "FAIL:", k, v, w,
             same ? " (identical)" : sprintf(" (%s %g)", kind, kind == "rel" ? r : d)
      if (!ok) bad = 1 }
    END { for (k in want) if (!(k in seen)) { print "FAIL: the run gave no " k " (committed in " file ")"; bad = 1 }
          exit bad }' "$file" - || failures=$((failures + 1))
}

# write_reference FILE ABOUT COMMAND < ROWS: FILE with ABOUT and COMMAND as `#` lines, then the
# `key,value` rows (to a temporary file, then renamed: test::write_reference's format).
write_reference() {
  { echo "# $2"; echo "# regenerate: $3"; echo "key,value"; cat; } > "$1.tmp" && mv "$1.tmp" "$1" &&
    echo "wrote $1"
}

# The samples' make targets of the quickstart (QUICK_SAMPLES, seed 1) under OUT=$1.
quickstart_sample_files() {
  make -s -C "$root/pipelines" print-quickstart_RESULT-files OUT="$1" |
    tr ' ' '\n' | sed -n 's|/result\.h5$|/sample.h5|p'
}
