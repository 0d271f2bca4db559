#!/usr/bin/env bash
# The README's Slurm array job, run for real: starts a single-node cluster
# (tools/slurm-local.sh), submits the README's job script exactly as README.md writes it with
# sbatch (its --array=0-7; --cpus-per-task set to 1 on the command line, this node having
# fewer CPUs than the script asks for), the README's merge as a job depending on the array
# (afterok), and checks that the merged sweep.csv, sweep.json and sweep.md are byte for byte
# those of the same sweep run unsharded. Prints how long each part took. Exit status 0 when
# they are identical, 1 when not or when a job failed, 2 when the cluster cannot start.
#   tools/slurm-test.sh [BIN]     BIN: the directory holding trajsim (default build/bin)
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$PWD
bin=$(cd "${1:-build/bin}" && pwd)
[ -x "$bin/trajsim" ] || { echo "slurm-test: no trajsim in $bin" >&2; exit 2; }

cluster=$(mktemp -d /tmp/trajsim-slurm.XXXXXX)
work=$(mktemp -d /tmp/trajsim-slurm-work.XXXXXX)
trap '"$repo/tools/slurm-local.sh" stop "$cluster"; rm -rf "$work" "$cluster"' EXIT
tools/slurm-local.sh start "$cluster" || exit 2
export SLURM_CONF=$cluster/slurm.conf
export PATH=$bin:$PATH

# the job script and the merge command, as the README gives them
awk '/^A Slurm array job/ {f = 1} f && /^```/ && n++ == 1 {exit} f && n == 1 && !/^```/' README.md >"$work/array.sh"
merge=$(grep -m1 '^trajsim merge shards/\* --out ' README.md)
grep -q '^#SBATCH --array=' "$work/array.sh" && [ -n "$merge" ] ||
  { echo "slurm-test: the README's Slurm section has no array script or merge line" >&2; exit 1; }
out=${merge##* --out }
echo "slurm-test: the README's job script:"
sed 's/^/  | /' "$work/array.sh"
echo "slurm-test: and its merge: $merge"

# the jobs run where they were submitted: the scenarios and models beside them
cd "$work"
ln -s "$repo/scenarios" scenarios
ln -s "$repo/models" models
t0=$(date +%s.%N)
array=$(sbatch --parsable --cpus-per-task=1 -o 'slurm-%A_%a.out' array.sh)
echo "slurm-test: submitted the array job $array"
status=0
merge_job=$(timeout 900 sbatch --parsable --wait --dependency="afterok:$array" --kill-on-invalid-dep=yes \
  -o slurm-merge.out --job-name=merge --wrap "$merge") || status=$?
t1=$(date +%s.%N)
# every array task and the merge COMPLETED (exit 0): sbatch --wait alone also returns 0 for a
# merge cancelled because a task failed
states=$({ scontrol show job "$array"; [ -n "$merge_job" ] && scontrol show job "$merge_job"; } 2>&1 |
  { grep -o 'JobState=[A-Z_]*' || echo JobState=UNKNOWN; } | sort | uniq -c | tr -s ' ')
echo "slurm-test: job states:$states"
if [ "$status" -ne 0 ] || [ "$(echo "$states" | grep -vc 'JobState=COMPLETED')" -ne 0 ]; then
  echo "slurm-test: the jobs did not all complete (sbatch --wait: $status); their output:" >&2
  tail -n 20 slurm-*.out >&2 || true
  exit 1
fi
shards=$(ls -d shards/* | wc -l)
echo "slurm-test: $shards shards and the merge done in $(awk -v a="$t0" -v b="$t1" 'BEGIN {printf "%.1f", b - a}') s"

trajsim sweep scenarios/sweeps/jerk_sweep.yaml --jobs "$(nproc)" --quiet --out unsharded >/dev/null
t2=$(date +%s.%N)
echo "slurm-test: the unsharded sweep in $(awk -v a="$t1" -v b="$t2" 'BEGIN {printf "%.1f", b - a}') s"
for f in sweep.csv sweep.json sweep.md; do
  if ! cmp "$out/$f" "unsharded/$f"; then
    echo "slurm-test: $f of the Slurm sweep differs from the unsharded one" >&2
    exit 1
  fi
done
echo "slurm-test: sweep.csv, sweep.json and sweep.md identical byte for byte ($(wc -l <unsharded/sweep.csv) lines of sweep.csv)"
