#!/usr/bin/env bash
# mesh2points' command line (DESIGN.md §6): rockgen surfaces → particles.h5 that h5dump reads;
# bad input (open, self-intersecting, empty, random bytes, missing file, negative spacing) →
# exit status 1, a message naming the problem, and no output file left behind.
set -u
bindir="$(cd "${PDCGM_BIN:?PDCGM_BIN must point at the built tools}" && pwd)"
bin="$bindir/mesh2points"
source "${PDCGM_SOURCE_DIR:?PDCGM_SOURCE_DIR must point at the source tree}/tests/support/cli_common.sh"


# A closed tetrahedron (OFF), the same with one face missing, and a cube whose top corner
# (1,1,1) is pulled through the bottom face: closed and manifold but self-intersecting.
cat > tet.off <<'END_OFF'
OFF
4 4 0
0 0 0
0.01 0 0
0 0.01 0
0 0 0.01
3 0 2 1
3 0 1 3
3 0 3 2
3 1 2 3
END_OFF
head -n 9 tet.off | sed 's/^4 4 0$/4 3 0/' > open.off
# The same, truncated: the header promises a face the file lacks.
head -n 8 tet.off > truncated.off
cat > folded.off <<'END_OFF'
OFF
8 12 0
0 0 0
0.01 0 0
0.01 0.01 0
0 0.01 0
0 0 0.01
0.01 0 0.01
0.005 0.005 -0.005
0 0.01 0.01
3 0 2 1
3 0 3 2
3 4 5 6
3 4 6 7
3 0 1 5
3 0 5 4
3 1 2 6
3 1 6 5
3 2 3 7
3 2 7 6
3 3 0 4
3 3 4 7
END_OFF
: > empty.stl
head -c 2000 /dev/urandom > random.stl

expect 1 "border edge" -- open.off --spacing 0.002
expect 1 "intersects itself" -- folded.off --spacing 0.002
expect 1 "malformed" -- truncated.off
expect 1 "empty" -- empty.stl
expect 1 "" -- random.stl
expect 1 "missing.stl: no such file" -- missing.stl
# Lengths are metres: 2 (mm meant) is refused with the metre value suggested; a surface in mm
# read as metres (10 m across) is refused with --unit mm suggested.
expect 1 "did you mean 0.002" -- tet.off --spacing 2
expect 1 "did you mean 0.006" -- tet.off --horizon 6
sed 's/0\.01/10/g' tet.off > tet_mm.off
expect 1 "give --unit mm" -- tet_mm.off
"$bin" tet_mm.off --unit mm --method lattice --spacing 0.002 -o mm.h5 -q || fail "mesh2points --unit mm exited $?"
# A run that fails reports no surface done: no "100 %" before the error.
"$bin" open.off --spacing 0.002 -o out.h5 2>err.txt
grep -q "100 %" err.txt && fail "mesh2points reported 100 % before its error: $(cat err.txt)"
expect 1 "scale-range" -- tet.off --scale-range 0.9:x
expect 1 "spacing" -- tet.off --spacing -0.001
expect 2 "" -- tet.off --method voxels

# The embedded default: generated rocks → particles.h5 (tet and lattice), readable by h5dump.
"$bindir/rockgen" -n 3 --size 0.014:0.016 --seed 3 -o rocks -q || fail "rockgen exited $?"
"$bin" rocks/*.stl --spacing 0.003 -o p.h5 -q || fail "mesh2points (tet) exited $?"
"$bin" rocks/*.stl --spacing 0.002 --method lattice --material cement -o l.h5 -q ||
  fail "mesh2points (lattice) exited $?"
"$bin" rocks/*.stl --spacing 0.003 --repeat 2 --scale-range 0.9:1.1 -o r.h5 -q ||
  fail "mesh2points --repeat exited $?"
if command -v h5dump >/dev/null; then
  h5dump -H p.h5 >dump.txt 2>&1 || fail "h5dump cannot read p.h5"
  grep -q '"particles"' <(h5dump -a /stage p.h5) || fail "p.h5 stage is not particles"
  grep -q "rock-0001#1" <(h5dump -d /bodies/name r.h5) || fail "r.h5 lacks the second copy's name"
  grep -q "cement" <(h5dump -H l.h5) || fail "l.h5 has no cement material"
fi

[ "$failures" -eq 0 ] && echo "mesh2points CLI: all checks passed"
exit "$failures"
