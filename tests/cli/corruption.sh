#!/usr/bin/env bash
# Corrupted files are detected (libpd/src/h5.cpp, README "Data schema"): every dataset the
# tools write carries HDF5's Fletcher32 checksum and the metadata HDF5 1.10's checksums. For
# each kind of file — particles.h5 (mesh2points), packing.h5 (pack), sample.h5 (cement),
# result.h5 (pdsolve) and a checkpoint — a small one has bytes flipped in one dataset's raw
# data, and the tool that reads it next exits 1 with one message that names the file and the
# dataset and says the file is corrupted, HDF5's own error stack unprinted, no output left.
# Flips in an object header and in the superblock (metadata) give the same clear error.
set -u
bindir="$(cd "${PDCGM_BIN:?PDCGM_BIN must point at the built tools}" && pwd)"
source "${PDCGM_SOURCE_DIR:?PDCGM_SOURCE_DIR must point at the source tree}/tests/support/cli_common.sh"
run() { "$@" >log.txt 2>&1 || { fail "$* exited $?: $(tail -3 log.txt)"; return 1; }; }
if ! command -v h5dump >/dev/null || ! command -v h5ls >/dev/null; then
  echo "FAIL: h5dump and h5ls (hdf5-tools, scripts/install-deps.sh) are needed"
  exit 1
fi

# raw_offset FILE DATASET: the byte offset in FILE of 32 bytes from the second half of
# DATASET's data, found by content — a chunk below 65536 values is stored as written (not
# deflated), so the dataset's little-endian bytes appear in the file as they are, and a match
# found once only is that chunk, not metadata. Empty when there is no such window.
raw_offset() {
  h5dump -d "$2" -b LE -o raw.bin "$1" >/dev/null 2>&1 || return
  local size start pat hits
  size="$(stat -c %s raw.bin)"
  for ((start = size / 2; start + 32 <= size; start += 8)); do
    pat="$(od -An -tx1 -j "$start" -N 32 raw.bin | tr -d ' \n' | sed 's/../\\x&/g')"
    # grep matches within lines: a window holding a newline byte cannot match.
    case "$pat" in *'\x0a'*) continue ;; esac
    hits="$(LC_ALL=C grep -obUaP "$pat" "$1" | cut -d: -f1)"
    [ "$(printf '%s\n' "$hits" | grep -c .)" -eq 1 ] && { echo "$hits"; return; }
  done
}

# header_offset FILE OBJECT: the address of OBJECT's object header (h5ls -v "Location: 1:ADDR").
header_offset() { h5ls -v "$1/$2" 2>/dev/null | awk '/Location:/ { split($2, a, ":"); print a[2]; exit }'; }

# flip FILE OFFSET [COUNT]: complements COUNT (default 4) bytes at OFFSET in place.
flip() {
  local i b
  for ((i = 0; i < ${3:-4}; i++)); do
    b="$(od -An -tu1 -j $(($2 + i)) -N 1 "$1" | tr -d ' ')"
    printf "$(printf '\\%03o' $((255 - b)))" | dd of="$1" bs=1 seek=$(($2 + i)) conv=notrunc status=none
  done
}

# corrupt GOOD BAD DATASET: BAD = GOOD with 4 bytes of DATASET's raw data flipped.
corrupt() {
  local off
  off="$(raw_offset "$1" "$3")"
  [ -n "$off" ] || { fail "$1: no unique window of $3's data found in the file"; return 1; }
  cp "$1" "$2"
  flip "$2" "$off"
}

# one_message: the last run's stderr is the tool's one error line, without HDF5's stack.
one_message() {
  ! grep -q "HDF5-DIAG\|#000:" err.txt || fail "$1: HDF5's error stack reached stderr: $(head -3 err.txt)"
  [ "$(grep -c . err.txt)" -eq 1 ] || fail "$1: expected one line on stderr, got: $(cat err.txt)"
}

# The files, small: 3 generated rocks in lattice points of 3 mm, a 6-rock drop, the 10 × 20 mm
# cement cylinder of tests/cli/pdsolve.sh with rigid platens, loaded past its peak (0.4 s).
run "$bindir/rockgen" -n 3 --size 0.014:0.020 --seed 1 -o rocks -q
run "$bindir/mesh2points" rocks/*.stl --method lattice --spacing 0.003 -o particles.h5 -q
run "$bindir/pack" particles.h5 -o packing.h5 --count 6 --max-time 0.05 -q
run "$bindir/rockgen" --cylinder 0.01:0.02 -o cyl.stl -q
run "$bindir/mesh2points" cyl.stl --method lattice --spacing 0.00125 --material cement \
  --horizon 0.00375 -o cyl.h5 -q
run "$bindir/cement" cyl.h5 --platens rigid -o sample.h5 -q
run "$bindir/pdsolve" sample.h5 --strain-rate 20 --max-strain 0.01 --history-every 20 \
  --output-every 100 --checkpoint-every 400 --keep-checkpoint --checkpoint ckpt.h5 -o result.h5 -q

# Every dataset of every kind is chunked with the checksum, except an empty one (no data to
# check, and HDF5 allows no chunk in an extent of 0: the sample's bondable_pairs {0, 2}).
for f in particles.h5 packing.h5 sample.h5 result.h5 ckpt.h5; do
  for d in $(h5ls -r "$f" | awk '$2 == "Dataset" && $3 !~ /^\{0[,}]/ { print $1 }'); do
    h5dump -p -H -d "$d" "$f" | grep -q "CHECKSUM FLETCHER32" || fail "$f: $d has no Fletcher32 checksum"
  done
done

# The intact files read (the same commands as on the corrupted ones below).
run "$bindir/pack" particles.h5 --count 6 --max-time 0.05 -q -o out.h5
run "$bindir/cement" packing.h5 --scheme none -q -o out.h5
run "$bindir/pdsolve" sample.h5 --strain-rate 20 --max-strain 0.001 -q -o out.h5
run "$bindir/pdsolve" --restart ckpt.h5 -q -o out.h5
rm -f out.h5 out.xmf

# Raw data: the reading tool names the file and the dataset, and the tool to regenerate it.
check_raw() {  # check_raw TOOL FILE DATASET WRITER ARGS...: FILE's DATASET corrupted, read by TOOL
  local tool="$1" file="$2" dataset="$3" writer="$4"
  shift 4
  corrupt "$file" "bad_$file" "$dataset" || return
  bin="$bindir/$tool" expect 1 "bad_$file: dataset $dataset failed its checksum: the file is corrupted; regenerate it with $writer" \
    -- "${@/#FILE/bad_$file}"
  one_message "$tool on bad_$file"
  [ ! -e out.h5.ckpt.h5 ] && [ ! -e out.xmf ] || fail "$tool on bad_$file left a checkpoint or an .xmf"
}
check_raw pack particles.h5 /points/x mesh2points FILE --count 6 --max-time 0.05 -q
check_raw cement packing.h5 /packing/translation pack FILE --scheme none -q
check_raw pdsolve sample.h5 /points/normal cement FILE --strain-rate 20 --max-strain 0.001 -q
check_raw pdsolve ckpt.h5 /state/f8/v pdsolve --restart FILE -q

# result.h5 → postproc: the stress column it reads; no report left behind.
corrupt result.h5 bad_result.h5 /history/stress &&
  {
    "$bindir/postproc" bad_result.h5 -o report -q >out.txt 2>err.txt
    rc=$?
    [ "$rc" -eq 1 ] || fail "postproc on bad_result.h5 exited $rc, expected 1 ($(cat err.txt))"
    grep -q "bad_result.h5: dataset /history/stress failed its checksum: the file is corrupted; regenerate it with pdsolve" err.txt ||
      fail "postproc on bad_result.h5: $(cat err.txt)"
    one_message "postproc on bad_result.h5"
    [ ! -e report ] || [ -z "$(ls -A report)" ] || fail "postproc left files in report/: $(ls report)"
  }

# Metadata: 4 bytes inside the object header of /points/x (40 bytes past its start: past the
# signature, among its messages) and inside the superblock (offset 20: the address of its
# extension).
addr="$(header_offset sample.h5 /points/x)"
if [ -z "$addr" ]; then
  fail "h5ls -v gives no location for sample.h5/points/x"
else
  cp sample.h5 bad_header.h5
  flip bad_header.h5 $((addr + 40))
  bin="$bindir/pdsolve" expect 1 "bad_header.h5: the HDF5 metadata of /points/x failed its checksum: the file is corrupted; regenerate it with cement" \
    -- bad_header.h5 -q
  one_message "pdsolve on bad_header.h5"
fi
cp sample.h5 bad_superblock.h5
flip bad_superblock.h5 20
bin="$bindir/pdsolve" expect 1 "bad_superblock.h5: the superblock failed its checksum: the file is corrupted" -- bad_superblock.h5 -q
one_message "pdsolve on bad_superblock.h5"

[ "$failures" -eq 0 ] && echo "corruption: all checks passed"
exit "$failures"
