#!/usr/bin/env bash
# A real XDMF client (docs/postproc.md "ParaView files"): every XDMF file a report writes, and
# pdsolve's sidecar, opened with ParaView's own readers (vtkXdmfReader, vtkXdmf3Reader, from
# Debian's python3-paraview) — the point count, the points and the damage, u and body arrays
# against the HDF5 file, bit for bit (tests/support/xdmf_check.py). The report: two 10 × 20 mm
# cement cylinders (tests/cli/pdsolve.sh), one between PD platen bodies (three bodies, the
# default adaptive frames: 2,780 steps thinned to 20 frames, so the file ParaView reads is the
# copy pdsolve made after deleting frames, pd/frame_schedule.hpp) and one between rigid platens
# with a frame at every history row.
# (Debian 12's python3-vtk9 has neither reader: its VTK 9.1 is built without IOXdmf2/IOXdmf3.)
# scripts/install-deps.sh installs python3-paraview, so a missing reader is a failure;
# PDCGM_NO_VTK=1 skips the test where it is not installed (local runs only).
set -u
bindir="$(cd "${PDCGM_BIN:?PDCGM_BIN must point at the built tools}" && pwd)"
src="${PDCGM_SOURCE_DIR:?PDCGM_SOURCE_DIR must point at the source tree}"
if [ "${PDCGM_NO_VTK:-0}" = 1 ]; then
  echo "SKIP: PDCGM_NO_VTK=1 (the XDMF files are not opened with ParaView's readers)"
  exit 0
fi
# The Python that has ParaView's VTK: Debian's python3 (python3-paraview installs into its
# dist-packages), else ParaView's pvpython.
python=""
for p in python3 /usr/bin/python3 pvpython; do
  if command -v "$p" >/dev/null &&
     "$p" -c "import vtkmodules.vtkIOXdmf2, vtkmodules.vtkIOXdmf3" >/dev/null 2>&1; then
    python="$p"
    break
  fi
done
if [ -z "$python" ]; then
  echo "FAIL: no Python with ParaView's XDMF readers (vtkmodules.vtkIOXdmf2, vtkIOXdmf3):" \
       "install python3-paraview (scripts/install-deps.sh), or set PDCGM_NO_VTK=1 to skip"
  exit 1
fi
source "$src/tests/support/cli_common.sh"
run() { "$@" >log.txt 2>&1 || { fail "$* exited $?: $(tail -3 log.txt)"; return 1; }; }
check() { "$python" "$src/tests/support/xdmf_check.py" "$@" || fail "xdmf_check.py $*"; }

run "$bindir/rockgen" --cylinder 0.01:0.02 -o cyl.stl -q
run "$bindir/mesh2points" cyl.stl --method lattice --spacing 0.00125 --material cement \
  --horizon 0.00375 -o cyl.h5 -q
run "$bindir/cement" cyl.h5 --platens body -o body_sample.h5 -q
run "$bindir/cement" cyl.h5 --platens rigid -o rigid_sample.h5 -q
mkdir -p results
run "$bindir/pdsolve" body_sample.h5 --strain-rate 20 --max-strain 0.01 --history-every 20 \
  -o results/body.h5 -q
run "$bindir/pdsolve" rigid_sample.h5 --strain-rate 20 --max-strain 0.01 --history-every 20 \
  --output-every 20 -o results/rigid.h5 -q
run "$bindir/postproc" results/body.h5 results/rigid.h5 -o report -q

# Every .xmf of the report: <name>_peak.xmf and <name>_end.xmf per result, nothing else.
want="body_end.xmf body_peak.xmf rigid_end.xmf rigid_peak.xmf"
got="$(cd report && ls ./*.xmf 2>/dev/null | sed 's|^\./||' | sort | tr '\n' ' ')"
[ "$got" = "$want " ] || fail "report/ holds XDMF files '$got', expected '$want'"
for f in report/*.xmf; do
  name="$(basename "$f" .xmf)"
  check "$f" "results/${name%_*}.h5" "${name##*_}"
done
# The body result has three bodies, so body is not one value throughout.
[ "$(h5dump -d /bodies/kind results/body.h5 | grep -c '(0): 1, 2, 2')" -eq 1 ] ||
  fail "results/body.h5: expected bodies cement, platen, platen"
# pdsolve's sidecars: temporal collections of every frame.
for r in body rigid; do check "results/$r.xmf" "results/$r.h5" all; done

[ "$failures" -eq 0 ] && echo "XDMF reader: all checks passed"
exit "$failures"
