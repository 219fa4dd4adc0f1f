#!/usr/bin/env bash
# Submits a pipeline sweep to Slurm (pipelines/Makefile with SCHEDULER=slurm): one job per
# stage, each stage an sbatch job array of one task per file, each waiting for the stage
# before it (afterok):
#   1. particles       rockgen → mesh2points (one task)
#   2. packings        one task per packing seed
#   3. results         one task per sample: cement → pdsolve (and the cylinder)
#   4. report          postproc over all results
# Every task runs `make FILE` with the same variables, so a task that finds its file up to date
# does nothing, and a failed sweep is resumed by submitting it again.
#
# usage: slurm_sweep.sh TARGET OUT [VAR=VALUE...]
#   TARGET   quickstart, scheme1, scheme2, scheme3, paper, brazilian or triaxial
#   VAR=...  the make variables of the sweep (the Makefile passes its command-line ones)
# environment:
#   MAKEFILE      the pipelines Makefile (required)
#   SLURM_CPUS    CPUs per task (default 2); also the tools' OpenMP threads
# The sweep's RANKS=N (make variable, default 1) gives each sample's task N tasks of
# SLURM_CPUS CPUs: pdsolve runs under mpirun inside the allocation (docs/mpi.md).
#   SBATCH_ARGS   extra sbatch arguments, e.g. "--partition=compute --time=12:00:00"
#   SLURM_WAIT    1: wait until the report job has finished and return its status
#   SLURM_STOP_LEAD  seconds before a task's time limit at which Slurm sends it SIGTERM
#                 (default 120): pdsolve then checkpoints and stops, and the sweep submitted
#                 again continues each stopped sample from its checkpoint (docs/pipelines.md)
set -euo pipefail
target="${1:?usage: slurm_sweep.sh TARGET OUT [VAR=VALUE...]}"
out="${2:?usage: slurm_sweep.sh TARGET OUT [VAR=VALUE...]}"
shift 2
makefile="${MAKEFILE:?MAKEFILE must name pipelines/Makefile}"
cpus="${SLURM_CPUS:-2}"
command -v sbatch > /dev/null || {
  echo "slurm_sweep: sbatch not found: run on a Slurm login node, or use SCHEDULER=local" >&2
  exit 1
}

# The sweep's variables, quoted for the job scripts; the scheduler itself is local inside a job.
vars=()
ranks=1
for v in "$@"; do
  case "$v" in SCHEDULER=* | THREADS=*) ;; *) vars+=("$v") ;; esac
  case "$v" in RANKS=*) ranks="${v#RANKS=}" ;; esac
done
# Open MPI does not start as root without its two variables (a container, a test cluster):
# say so before submitting, not in every sample task's log.
if [ "$ranks" -gt 1 ] && [ "$(id -u)" = 0 ] && [ -z "${OMPI_ALLOW_RUN_AS_ROOT:-}" ] &&
  mpirun --version 2> /dev/null | grep -qi "open mpi"; then
  echo "slurm_sweep: RANKS=$ranks as root: Open MPI's mpirun refuses to run as root; export" \
    "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 (the jobs inherit it) or submit as a user" >&2
  exit 1
fi
vars+=("SCHEDULER=local" "THREADS=$cpus" "OUT=$out")
quoted="$(printf '%q ' "${vars[@]}")"

jobs="$out/slurm"
mkdir -p "$jobs"
list() {  # list NAME VAR: the files of a stage, one per line, into $jobs/NAME.txt
  env -u MAKEFLAGS -u MFLAGS -u MAKELEVEL make -s -f "$makefile" "${vars[@]}" "print-$2-files" |
    tr ' ' '\n' | sed '/^$/d' > "$jobs/$1.txt"
  wc -l < "$jobs/$1.txt"
}
n_pack="$(list packings PACKING)"
n_res="$(list results "${target}_RESULT")"
[ "$n_res" -gt 0 ] || { echo "slurm_sweep: target $target has no result files" >&2; exit 2; }

# A job script that makes line SLURM_ARRAY_TASK_ID of a list (or a fixed target).
# Slurm signals only this shell (--signal=B:...), and a recipe's shell need not pass a signal
# on: make runs as a job of its own process group (set -m), which the shell's trap signals
# whole, so that pdsolve (under mpirun: every rank) gets the SIGTERM and checkpoints; the
# script then waits for the whole group, since Slurm kills what is left once it exits.
# PDSOLVE_CONTINUE=1: a pdsolve whose checkpoint exists continues from it.
script() {  # script NAME WHAT
  cat > "$jobs/$1.sh" <<JOB
#!/usr/bin/env bash
set -euo pipefail
unset MAKEFLAGS MFLAGS MAKELEVEL
export OMP_WAIT_POLICY=passive PDSOLVE_CONTINUE=1
what="$2"
[ "\$what" = list ] && what="\$(sed -n "\${SLURM_ARRAY_TASK_ID}p" "$jobs/$1.txt")"
set -m
make -f $(printf '%q' "$makefile") $quoted "\$what" &
child=\$!
trap 'kill -TERM -- "-\$child" 2>/dev/null || true' TERM INT
status=0
wait "\$child" || status=\$?
# A trapped signal ends the wait early: wait again for make's own status.
while kill -0 "\$child" 2>/dev/null; do
  status=0
  wait "\$child" || status=\$?
done
while kill -0 -- "-\$child" 2>/dev/null; do sleep 1; done
exit "\$status"
JOB
  chmod +x "$jobs/$1.sh"
}
script particles particles
script packings list
script results list
script report "$target"

submit() {  # submit NAME DEPENDENCY [sbatch args...]: prints the job id
  local name="$1" dep="$2"
  shift 2
  # shellcheck disable=SC2086
  sbatch --parsable --job-name="pdcgm-$target-$name" --cpus-per-task="$cpus" \
    --output="$jobs/$name-%A_%a.log" ${dep:+--dependency=afterok:$dep} ${SBATCH_ARGS:-} "$@" \
    "$jobs/$name.sh"
}
j1="$(submit particles "")"
j2="$j1"
[ "$n_pack" -gt 0 ] && j2="$(submit packings "$j1" --array=1-"$n_pack")"
j3="$(submit results "$j2" --array=1-"$n_res" --ntasks="$ranks" --signal=B:TERM@"${SLURM_STOP_LEAD:-120}")"
wait_arg=()
[ "${SLURM_WAIT:-0}" = 1 ] && wait_arg=(--wait)
echo "slurm_sweep: $target: jobs $j1 (particles), $j2 ($n_pack packings), $j3 ($n_res samples)," \
  "report after them; logs in $jobs" >&2
j4="$(submit report "$j3" "${wait_arg[@]}")"
echo "slurm_sweep: report job $j4 → $out/$target/report" >&2
