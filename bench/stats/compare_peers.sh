#!/bin/sh
# Side by side: preylab's Monte Carlo paired permutation test against R coin (symmetry_test,
# approximate) and SciPy (permutation_test, paired), on the same data at equal B, one thread.
#
# Usage: bench/stats/compare_peers.sh BUILD_DIR [B] [N]
#   BUILD_DIR: a Release build holding bench/stats/preylab_stats_time_permutation, e.g.
#     cmake -S . -B build/stats-release -G Ninja -DCMAKE_BUILD_TYPE=Release
#     cmake --build build/stats-release --target preylab_stats_time_permutation
# Peers that are not installed are skipped. Prints one line per tool: p-value, seconds, ratio.
set -eu
build=$1
resamples=${2:-100000}
pairs=${3:-360}
timer="$build/bench/stats/preylab_stats_time_permutation"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
data="$work/pairs.csv"

# The same data for everyone: N pairs, b = a + small shift + noise (seeded).
python3 - "$data" "$pairs" <<'PY'
import random, sys
rng = random.Random(2005)
with open(sys.argv[1], "w") as out:
    out.write("a,b\n")
    for _ in range(int(sys.argv[2])):
        a = rng.gauss(10.0, 2.0)
        out.write(f"{a + rng.gauss(0.05, 1.0):.6f},{a:.6f}\n")
PY

export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
ours=$("$timer" "$data" "$resamples" 1)
ours_s=$(echo "$ours" | cut -d' ' -f3)
echo "preylab  N=$pairs B=$resamples p=$(echo "$ours" | cut -d' ' -f1) time=${ours_s}s ratio=1"

if Rscript -e 'library(coin)' >/dev/null 2>&1; then
  r_out=$(Rscript -e "
    suppressMessages(library(coin)); d <- read.csv('$data'); n <- nrow(d)
    long <- data.frame(y = c(d\$a, d\$b), g = factor(rep(c('a','b'), each = n)),
                       block = factor(rep(seq_len(n), 2)))
    set.seed(1)
    t <- system.time(p <- pvalue(symmetry_test(y ~ g | block, data = long,
      distribution = approximate(nresample = $resamples), alternative = 'greater')))
    cat(format(as.numeric(p), digits = 6), t[['elapsed']], '\n')")
  r_s=$(echo "$r_out" | cut -d' ' -f2)
  echo "R coin   N=$pairs B=$resamples p=$(echo "$r_out" | cut -d' ' -f1) time=${r_s}s" \
    "ratio=$(python3 -c "print(f'{$r_s / $ours_s:.1f}')")"
else
  echo "R coin   not installed, skipped"
fi

py=/usr/bin/python3
if "$py" -c 'import scipy' >/dev/null 2>&1; then
  s_out=$("$py" - "$data" "$resamples" <<'PY'
import sys, time
import numpy as np
from scipy import stats
d = np.loadtxt(sys.argv[1], delimiter=",", skiprows=1)
B = int(sys.argv[2])
start = time.perf_counter()
r = stats.permutation_test((d[:, 0], d[:, 1]), lambda x, y, axis: np.sum(x - y, axis=axis),
                           permutation_type="samples", n_resamples=B, batch=10000,
                           alternative="greater", vectorized=True, random_state=1)
print(f"{r.pvalue:.6g} {time.perf_counter() - start:.3f}")
PY
)
  s_s=$(echo "$s_out" | cut -d' ' -f2)
  echo "SciPy    N=$pairs B=$resamples p=$(echo "$s_out" | cut -d' ' -f1) time=${s_s}s" \
    "ratio=$(python3 -c "print(f'{$s_s / $ours_s:.1f}')")"
else
  echo "SciPy    not installed, skipped"
fi
