#!/usr/bin/env bash
# Mutation testing by hand-picked mutants (not part of CI; docs/testing.md keeps the last run).
#
# Each mutant is one plausible bug: a sed expression applied to one source file of a scratch
# copy of the tree (never to the tree itself). The copy is built incrementally and the unit
# tests run with ctest; a mutant that no test fails "survives". The mutant must change the
# file (checked), and a mutant that does not compile is reported as such, not as killed.
#
#   scripts/mutate.sh                 all mutants
#   scripts/mutate.sh ID...           only these (e.g. scripts/mutate.sh gain-swap peak-k2)
#   SCRATCH=/tmp/x JOBS=1 scripts/mutate.sh
#
# Output: one line per mutant (KILLED / SURVIVED / NO-CHANGE / NO-BUILD) and a summary in
# $SCRATCH/results.txt; the failing tests of each killed mutant in $SCRATCH/logs/ID.log.
set -uo pipefail
SRC=$(cd "$(dirname "$0")/.." && pwd)
SCRATCH=${SCRATCH:-/tmp/wt-tests-scratch}
JOBS=${JOBS:-1}
COPY="$SCRATCH/src"
BUILD="$SCRATCH/build"
LOGS="$SCRATCH/logs"
CTEST_ARGS=${CTEST_ARGS:-"-L unit -j1 --timeout 300"}

# id | file | sed expression (one substitution, applied with sed -E -i)
MUTANTS=$(cat <<'EOF'
peak-k2|analysis/spectrum.cc|s/for \(int k = 1; k <= max_power; \+\+k\)/for (int k = 2; k <= max_power; ++k)/
norm2-smallest|analysis/spectrum.cc|s/svd\.singularValues\(\)\(0\) : 0\.0/svd.singularValues().minCoeff() : 0.0/
gain-swap|analysis/gain_check.cc|s/m\.kl_sagittal = p\.real\("learning\.kl_sagittal"\)/m.kl_sagittal = p.real("learning.kl_lateral")/
turn-degrees|analysis/gain_check.cc|s/p\.real\("learning\.turn_angle"\) \* M_PI \/ 180\.0/p.real("learning.turn_angle")/
rule-le|analysis/gain_check.cc|s/std::abs\(kf - kl\) < 1\.0/std::abs(kf - kl) <= 1.0/
margin-unvalidated|analysis/gain_check.cc|s/^  require_in_range\("--margin", margin, 0\.0, 1\.0\);//
marginal-ignored|analysis/gain_check.cc|s/v\.pass = !v\.marginal && /v.pass = /
round-floor|model/errors.cc|s/const double k = std::round\(r\);/const double k = std::floor(r);/
x-sign|analysis/lifted_model.cc|s/r_next \+ w_\.E \* \(x - r_after\)/r_next - w_.E * (x - r_after)/
gain-index|analysis/lifted_model.cc|s/per_waypoint\(s\.gains, k % s\.n, /per_waypoint(s.gains, (k + 1) % s.n, /
terminal-weight|analysis/lifted_model.cc|s/rw\.after\[static_cast<size_t>\(n\)\] = w\.beta \* std::pow\(w\.gamma, n - 1\)/rw.after[static_cast<size_t>(n)] = w.beta * std::pow(w.gamma, n)/
rnext-index|analysis/lifted_model.cc|s/r_next\.noalias\(\) \+= rw_\.before\[m - 1\] \* u;/r_next.noalias() += rw_.before[m] * u;/
poly-weight|analysis/characteristic_polynomial.cc|s/p\.K = kl \* w\.zeta \* w\.E \* w\.weight\(n\)/p.K = kl * w.zeta * w.E * w.weight(n - 1)/
theta-kf-sign|sweeps/boundary.cc|s/return Z \+ kl - kl \* kappa \* Z \/ \(z - E\);/return Z + kl + kl * kappa * Z \/ (z - E);/
boundary-kf-rounding|sweeps/boundary.cc|s/m\.kf_ds = base\.constant_gains\(\) \? g : base\.kf_ds/m.kf_ds = false ? g : base.kf_ds/
locus-kf-ds|sweeps/locus.cc|s/s\.base\.kf_ds \+ \(v - s\.base\.kf_ss\);/s.base.kf_ds;/
ss-ds-swap|analysis/iteration_model.cc|s/kf\[j\] = ss\[j\] \? m\.kf_ss : m\.kf_ds;/kf[j] = ss[j] ? m.kf_ds : m.kf_ss;/
learner-kf-swap|model/learner.cc|s/now\.single_support \? s_\.gains\.kf_single_support : s_\.gains\.kf_double_support/now.single_support ? s_.gains.kf_double_support : s_.gains.kf_single_support/
uncertainty-no-n|analysis/characteristic_polynomial.cc|s/const double rel = n \* dlambda \/ ml \+ rounding;/const double rel = dlambda \/ ml + rounding;/
dense-uncertainty-zero|analysis/iteration_model.cc|s/return static_cast<double>\(A\.rows\(\)\) \* std::numeric_limits<double>::epsilon\(\) \* A\.norm\(\);/return 0.0 * A.norm();/
region-marginal-counted|sweeps/region.cc|s/if \(map\.marginal_cell\[static_cast<size_t>\(c\)\]\) \{/if (false) {/
EOF
)

mkdir -p "$SCRATCH" "$LOGS"
echo "copying $SRC to $COPY"
mkdir -p "$COPY"
tar -C "$SRC" --exclude=./build --exclude=./.git -cf - . | tar -C "$COPY" -xf -

echo "baseline build in $BUILD (JOBS=$JOBS)"
cmake -S "$COPY" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DOILC_WERROR=ON >/dev/null || exit 2
cmake --build "$BUILD" -j "$JOBS" >"$LOGS/baseline-build.log" 2>&1 || { echo "baseline does not build"; exit 2; }
# shellcheck disable=SC2086
if ! ctest --test-dir "$BUILD" $CTEST_ARGS >"$LOGS/baseline-test.log" 2>&1; then
  echo "baseline tests fail: see $LOGS/baseline-test.log"
  exit 2
fi

wanted=" $* "
: >"$SCRATCH/results.txt"
while IFS='|' read -r id file expr; do
  [ -z "$id" ] && continue
  if [ $# -gt 0 ] && [[ "$wanted" != *" $id "* ]]; then continue; fi
  target="$COPY/$file"
  cp "$target" "$target.orig"
  sed -E -i "$expr" "$target"
  if cmp -s "$target" "$target.orig"; then
    verdict="NO-CHANGE"
  elif ! cmake --build "$BUILD" -j "$JOBS" >"$LOGS/$id.build.log" 2>&1; then
    verdict="NO-BUILD"
  else
    # shellcheck disable=SC2086
    if ctest --test-dir "$BUILD" $CTEST_ARGS >"$LOGS/$id.log" 2>&1; then
      verdict="SURVIVED"
    else
      verdict="KILLED ($(grep -c ' - .*(Failed\|Timeout\|SEGFAULT\|Exception)' "$LOGS/$id.log") tests: $(grep -o '[0-9]* - [A-Za-z0-9_.]*' "$LOGS/$id.log" | head -3 | sed 's/^[0-9]* - //' | paste -sd, -))"
    fi
  fi
  mv "$target.orig" "$target"
  touch "$target"  # the next build recompiles the original
  printf '%-24s %-40s %s\n' "$id" "$file" "$verdict" | tee -a "$SCRATCH/results.txt"
done <<<"$MUTANTS"
cmake --build "$BUILD" -j "$JOBS" >/dev/null 2>&1  # leave the copy built as the original
echo "results: $SCRATCH/results.txt"
