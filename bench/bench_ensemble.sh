#!/usr/bin/env bash
# Speed of `sok3 ensemble` on the example dispersion (examples/ensemble/paper_s4_dispersion.toml:
# paper_s4, exact flow + Magnus-4, [0, 30] at h = 1/8): the integration time the command prints
# ("in X s") and the wall time of the whole run, the medians of REPEATS runs of each configuration,
# run in turn (one thread, two threads, `mpirun -np 2` with one thread a rank when mpirun is there),
# the speed-ups of both, the cost of a sample-step on one core, the projections, and with --million
# the whole 10^6-sample run (wall time, the integration and the rest: the statistics, the files and
# the figures). A benchmark, not a test: it prints figures and asserts nothing.
#   bench_ensemble.sh SOK3 SOURCE MPI [--samples N] [--every N] [--repeats N] [--million]
# (MPI: 1 if SOK3 was built with MPI)
set -euo pipefail
sok3=$1 src=$(cd "$2" && pwd) mpi=$3
shift 3
samples=100000 every=8 repeats=5 million=0
while [ $# -gt 0 ]; do
  case $1 in
    --samples) samples=$2; shift 2 ;;
    --every) every=$2; shift 2 ;;
    --repeats) repeats=$2; shift 2 ;;
    --million) million=1; shift ;;
    *) echo "bench_ensemble.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# the example with an absolute base, N samples and the output every `every` steps
ensemble() { # FILE N
  sed -e "s|^samples = .*|samples = $2|" -e "s|^every = .*|every = $every|" \
      -e "s|^base = .*|base = \"$src/scenes/paper_s4.toml\"|" "$src/examples/ensemble/paper_s4_dispersion.toml" > "$1"
}
ensemble "$work/e.toml" "$samples"
# one run: the integration seconds it prints and the wall seconds
run() { # CONFIG FILE -> "integration wall"
  local out="$work/out" line start end
  rm -rf "$out"
  start=$(date +%s.%N)
  case $1 in
    t1) line=$("$sok3" ensemble "$2" --out "$out" --threads 1 2>&1 >/dev/null) ;;
    t2) line=$("$sok3" ensemble "$2" --out "$out" --threads 2 2>&1 >/dev/null) ;;
    np2) line=$(mpirun --allow-run-as-root --oversubscribe -np 2 "$sok3" ensemble "$2" --out "$out" --threads 1 2>&1 >/dev/null) ;;
  esac
  end=$(date +%s.%N)
  echo "$(sed -n 's/.* in \([0-9.]*\) s on .*/\1/p' <<<"$line") $(awk -v a="$start" -v b="$end" 'BEGIN { print b - a }')"
}
median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
configs="t1 t2"
[ "$mpi" = 1 ] && command -v mpirun >/dev/null && configs="t1 t2 np2"
declare -A times walls
for ((r = 0; r < repeats; ++r)); do
  for c in $configs; do
    read -r ti wa <<<"$(run "$c" "$work/e.toml")"
    times[$c]+="$ti " walls[$c]+="$wa "
  done
done
steps=240
echo "sok3 ensemble: $samples samples of paper_s4_dispersion (every = $every), medians of $repeats runs: the integration, and the whole run's wall time (statistics, files, figures, start-up)"
t1=$(tr ' ' '\n' <<<"${times[t1]}" | grep . | median)
w1=$(tr ' ' '\n' <<<"${walls[t1]}" | grep . | median)
for c in $configs; do
  m=$(tr ' ' '\n' <<<"${times[$c]}" | grep . | median)
  w=$(tr ' ' '\n' <<<"${walls[$c]}" | grep . | median)
  awk -v c="$c" -v m="$m" -v t1="$t1" -v w="$w" -v w1="$w1" -v all="${times[$c]}" 'BEGIN {
    printf "  %-4s integration %8.3f s, speed-up %.2fx;  wall %8.3f s, speed-up %.2fx   (integration runs: %s)\n", c, m, t1 / m, w, w1 / w, all }'
done
t2=$(tr ' ' '\n' <<<"${times[t2]}" | grep . | median)
awk -v t1="$t1" -v t2="$t2" -v n="$samples" -v s="$steps" 'BEGIN {
  ns = t1 / (n * s) * 1e9; per = t1 / n
  printf "  one core: %.1f ns per sample-step, %.2f us per sample (240 steps)\n", ns, per * 1e6
  printf "  projected: 10^6 samples %.1f s on 2 threads at the measured %.2fx; 10^9 samples on 1000 nodes x 64 cores %.1f s (integration only, linear scaling)\n", per * 1e6 * t2 / t1, t1 / t2, per * 1e9 / 64000 }'
awk -v t1="$t1" -v w1="$w1" -v n="$samples" 'BEGIN {
  rest = (w1 - t1) / n
  printf "  the rest of a run on one core: %.2f us per sample (statistics, which every rank does for its own samples, and rank 0'"'"'s per-sample files: final.csv, hist.csv)\n", rest * 1e6 }'
if [ "$million" = 1 ]; then
  ensemble "$work/m.toml" 1000000
  start=$(date +%s.%N)
  line=$("$sok3" ensemble "$work/m.toml" --out "$work/mout" --threads 2 2>&1 >/dev/null)
  end=$(date +%s.%N)
  integ=$(sed -n 's/.* in \([0-9.]*\) s on .*/\1/p' <<<"$line")
  awk -v a="$start" -v b="$end" -v i="$integ" -v l="$line" 'BEGIN {
    printf "  10^6 samples, 2 threads: wall %.1f s = integration %.1f s + the rest (set-up, statistics, files, figures) %.1f s\n  (%s)\n", b - a, i, b - a - i, l }'
fi
