#!/usr/bin/env bash
# Mutation testing by hand-picked mutants (not part of CI; docs/testing.md keeps the last run).
#
# Each mutant is one plausible bug: a sed expression applied to one source file of a scratch
# copy of the tree (never to the tree itself). The copy is built incrementally and the unit
# tests run with ctest; a mutant that no test fails "survives". The mutant must change the
# file (checked), and a mutant that does not compile is reported as such, not as killed.
#
#   scripts/mutate.sh                      all mutants, each against the whole unit suite
#   scripts/mutate.sh ID...                only these; an ID may be a glob (e.g. 'noise-*')
#   SCOPE=listed scripts/mutate.sh         each mutant against the test executables its row names
#                                          (built alone and run directly, with the row's gtest
#                                          filter: minutes instead of the whole suite); rows that
#                                          name none get the whole suite
#   DRY=1 scripts/mutate.sh                only check that every expression changes its file
#   SCRATCH=/tmp/x JOBS=1 scripts/mutate.sh
#
# BUILD (default $SCRATCH/build) is the copy's build directory and CMAKE_ARGS extra arguments of
# its configuration (e.g. -DCMAKE_CXX_COMPILER_LAUNCHER=ccache).
#
# Output: one line per mutant (KILLED / SURVIVED / NO-CHANGE / NO-BUILD) and a summary in
# $SCRATCH/results.txt; the failing tests of each killed mutant in $SCRATCH/logs/ID.log.
set -uo pipefail
SRC=$(cd "$(dirname "$0")/.." && pwd)
SCRATCH=${SCRATCH:-/tmp/wt-tests-scratch}
JOBS=${JOBS:-1}
SCOPE=${SCOPE:-all}
DRY=${DRY:-0}
COPY=${COPY:-$SCRATCH/src}
BUILD=${BUILD:-$SCRATCH/build}
LOGS="$SCRATCH/logs"
CTEST_ARGS=${CTEST_ARGS:-"-j1 --timeout 300"}
CMAKE_ARGS=${CMAKE_ARGS:-}

# id | file | sed expression (one substitution, applied with sed -E -i) | the test executables
# whose properties should kill it (SCOPE=listed) | optionally a --gtest_filter for them
MUTANTS=$(cat <<'EOF'
peak-k2|analysis/spectrum.cc|s/for \(int k = 1; k <= max_power; \+\+k\)/for (int k = 2; k <= max_power; ++k)/|second_route_test transient_metrics_test
norm2-smallest|analysis/spectrum.cc|s/svd\.singularValues\(\)\(0\) : 0\.0/svd.singularValues().minCoeff() : 0.0/|second_route_test
gain-swap|analysis/gain_check.cc|s/m\.kl_sagittal = p\.real\("learning\.kl_sagittal"\)/m.kl_sagittal = p.real("learning.kl_lateral")/|verdict_test
turn-degrees|analysis/gain_check.cc|s/p\.real\("walking\.turn_angle"\) \* M_PI \/ 180\.0/p.real("walking.turn_angle")/|verdict_test
rule-le|analysis/gain_check.cc|s/std::abs\(kf - kl\) < 1\.0/std::abs(kf - kl) <= 1.0/|verdict_test
margin-unvalidated|analysis/gain_check.cc|s/^  require_in_range\("--margin", margin, 0\.0, 1\.0\);//|verdict_test
marginal-ignored|analysis/gain_check.cc|s/v\.pass = !v\.marginal && /v.pass = /|verdict_test
round-floor|model/errors.cc|s/const double k = std::round\(r\);/const double k = std::floor(r);/|verdict_test parameters_test lifted_model_test
x-sign|analysis/lifted_model.cc|s/r_next \+ w_\.E \* \(x - r_after\)/r_next - w_.E * (x - r_after)/|lifted_model_test
gain-index|analysis/lifted_model.cc|s/per_waypoint\(s\.gains, k % s\.n, /per_waypoint(s.gains, (k + 1) % s.n, /|lifted_model_test
terminal-weight|analysis/lifted_model.cc|s/rw\.after\[static_cast<size_t>\(n\)\] = w\.beta \* std::pow\(w\.gamma, n - 1\)/rw.after[static_cast<size_t>(n)] = w.beta * std::pow(w.gamma, n)/|lifted_model_test
rnext-index|analysis/lifted_model.cc|s/r_next\.noalias\(\) \+= rw_\.before\[m - 1\] \* u;/r_next.noalias() += rw_.before[m] * u;/|lifted_model_test
poly-weight|analysis/characteristic_polynomial.cc|s/p\.K = kl \* w\.zeta \* w\.E \* w\.weight\(n\)/p.K = kl * w.zeta * w.E * w.weight(n - 1)/|characteristic_polynomial_test verdict_test
radius-eta-residual|analysis/characteristic_polynomial.cc|s/rate \* \(std::abs\(miss\) \+ psi_rounding\) \/ \(n - rate\)/rate * psi_rounding \/ (n - rate)/|radius_only_test
labudde-subdiagonal|analysis/mismatch_polynomial.cc|s/product \*= h\(i - k, i - k - 1\);/product *= h(i - k - 1, i - k);/|mismatch_polynomial_test
theta-kf-sign|sweeps/boundary.cc|s/return Z \+ kl - kl \* kappa \* Z \/ \(z - E\);/return Z + kl + kl * kappa * Z \/ (z - E);/|sweeps_test second_route_test
boundary-kf-rounding|sweeps/boundary.cc|s/m\.kf_ds = base\.constant_gains\(\) \? g : base\.kf_ds/m.kf_ds = false ? g : base.kf_ds/|sweeps_test second_route_test
locus-kf-ds|sweeps/boundary.cc|s/: base\.kf_ds \+ \(g - base\.kf_ss\);/: base.kf_ds;/|sweeps_test second_route_test
ss-ds-swap|analysis/iteration_model.cc|s/kf\[j\] = ss\[j\] \? m\.kf_ss : m\.kf_ds;/kf[j] = ss[j] ? m.kf_ds : m.kf_ss;/|second_route_test
learner-kf-swap|model/learner.cc|s/now\.single_support \? s_\.gains\.kf_single_support : s_\.gains\.kf_double_support/now.single_support ? s_.gains.kf_double_support : s_.gains.kf_single_support/|learner_test simulator_test
uncertainty-no-n|analysis/characteristic_polynomial.cc|s/const double rel = n \* dlambda \/ ml \+ rounding;/const double rel = dlambda \/ ml + rounding;/|characteristic_polynomial_test verdict_test
dense-uncertainty-zero|analysis/spectrum_routes.cc|s/return static_cast<double>\(A\.rows\(\)\) \* std::numeric_limits<double>::epsilon\(\) \* A\.norm\(\);/return 0.0 * A.norm();/|verdict_test
region-marginal-counted|sweeps/region.cc|s/if \(map\.marginal_cell\[static_cast<size_t>\(c\)\]\) \{/if (false) {/|sweeps_test verdict_test
noise-folded-erf|analysis/noise.cc|s/ \+ mean \* std::erf\(z \/ std::sqrt\(2\.0\)\);/ + mean;/|noise_test noise_disturbance_test noise_properties_test
noise-cop-height-scale|analysis/noise.cc|s/cop_scale_ = height_scale\(m\.plant, m\.b, defaults::kGravity\);/cop_scale_ = 1.0;/|noise_test noise_disturbance_test noise_properties_test
noise-touchdown-phase|analysis/noise.cc|s/const bool touchdown = !ss\(k\) && ss\(k \+ n_ - 1\);/const bool touchdown = ss(k) \&\& !ss(k + n_ - 1);/|noise_test noise_disturbance_test noise_properties_test
noise-cop-every-waypoint|analysis/noise.cc|s/cop\.start\.push_back\(ss\(k\) && !ss\(k - 1\)\);/cop.start.push_back(ss(k));/|noise_test noise_disturbance_test noise_properties_test
noise-sensor-axes|analysis/noise.cc|s/q % 2 == 0 \? o\.sensor_position_std : o\.sensor_velocity_std/q % 2 == 0 ? o.sensor_velocity_std : o.sensor_position_std/|noise_test noise_disturbance_test noise_properties_test
freq-spurious|analysis/frequency.cc|s/h\.spurious = 1;/h.spurious = 0;/|frequency_test
freq-q-sign|analysis/frequency.cc|s/for \(long double& q : h\.Q\) q = -q;/for (long double\& q : h.Q) q = +q;/|frequency_test
freq-p-sign|analysis/frequency.cc|s/h\.P = \{-\(E \+ K\), 1\.0L\};/h.P = {-(E - K), 1.0L};/|frequency_test
freq-certified-edge|analysis/frequency.cc|s/return \(1\.0 \+ m\.kf_ss\) \/ \(1\.0 \+ same_waypoint_weight_ratio\(m\)\);/return (1.0 + m.kf_ss) \/ (1.0 - same_waypoint_weight_ratio(m));/|frequency_test
arnoldi-one-run|analysis/arnoldi.cc|s/if \(!\(gap <= a\.rho_uncertainty \+ b\.rho_uncertainty \+/if (false \&\& !(gap <= a.rho_uncertainty + b.rho_uncertainty +/|arnoldi_test
arnoldi-history|analysis/arnoldi.cc|s/out\[A \* \(head \+ n \+ h\) \+ i\] = u\(n - W \+ h, i\);/out[A * (head + n + h) + i] = u(n - W + h - 1, i);/|arnoldi_test
arnoldi-frame|analysis/arnoldi.cc|s/const Eigen::Matrix2d Rt = rotation\(turn\)\.transpose\(\);/const Eigen::Matrix2d Rt = rotation(turn);/|arnoldi_test
robust-no-refinement|analysis/robustness.cc|s/if \(!refine .{2} o\.refine_starts == 0\) return out;/if (true) return out;/|robustness_test
robust-delay-ceil|analysis/robustness.cc|s/std::floor\(nom \+ s \* \(box\.delay_samples\.first - nom\)\)/std::ceil(nom + s * (box.delay_samples.first - nom))/|robustness_test
robust-sensitivity-sign|analysis/robustness.cc|s/- r\.nominal_spectral_radius\) \/ \(to - nom\);/- r.nominal_spectral_radius) \/ (nom - to);/|robustness_test
mismatch-height-sign|analysis/plant_mismatch.cc|s/return \(dz \+ p\.height_error\) \/ dz;/return (dz - p.height_error) \/ dz;/|mismatch_model_test
mismatch-sensor-mass|analysis/mismatch_model.cc|s/MeasurementKind::kForceSensor \? 1\.0 : 1\.0 \/ mass;/MeasurementKind::kForceSensor ? 1.0 \/ mass : 1.0;/|mismatch_model_test
mismatch-push-read|analysis/mismatch_model.cc|s/m\.d_d = pl\.measurement == MeasurementKind::kIdeal \? 1\.0 \/ mass : 0\.0;/m.d_d = pl.measurement == MeasurementKind::kIdeal ? 1.0 : 0.0;/|mismatch_model_test noise_test noise_disturbance_test
mpoly-last-weight|analysis/mismatch_polynomial.cc|s/sn = -c \* std::pow\(g, static_cast<long double>\(n - 1\)\);/sn = -c * std::pow(g, static_cast<long double>(n));/|mismatch_polynomial_test
mpoly-feedthrough|analysis/mismatch_polynomial.cc|s/scale\(b\.d_u, D\)\);  \/\/ N_0/scale(b.d_r, D));  \/\/ N_0/|mismatch_polynomial_test
fit-lag-std-width|analysis/log_fit.cc|s/out\.actuation_lag_std = 0\.5 \* \(/out.actuation_lag_std = (/|log_fit_test fit_spread_test
fit-covariance-scale|analysis/log_fit.cc|s/Eigen::MatrixXd out = c \* \(2\.0 \* cost \/ dof\);/Eigen::MatrixXd out = c * (cost \/ dof);/|log_fit_test fit_spread_test
fit-box-ends|analysis/log_fit.cc|s/clip\("model\.mass_error", 1\.0 \/ k_hi - 1\.0, k_lo > 0\.0 \? 1\.0 \/ k_lo - 1\.0 : HUGE_VAL\)/clip("model.mass_error", 1.0 \/ k_lo - 1.0, 1.0 \/ k_hi - 1.0)/|log_fit_test fit_spread_test
pareto-ties|analysis/pareto.cc|s/if \(b < best_before && b == group_min\)/if (b <= best_before \&\& b == group_min)/|pareto_test
pareto-best-t-iter|analysis/pareto.cc|s/\*std::max_element\(p\.stochastic_rms_per_t_iter\.begin\(\)/*std::min_element(p.stochastic_rms_per_t_iter.begin()/|pareto_test
prelearn-self|model/prelearn.cc|s/^    if \(i == q\.exclude\) continue;//|prelearn_test prelearn_validation_test
prelearn-metric-self|model/prelearn.cc|s/if \(i != exclude\) used\.push_back\(i\);/if (i != exclude - exclude - 1) used.push_back(i);/|prelearn_test prelearn_validation_test
prelearn-weight-squared|model/prelearn.cc|s/: 1\.0 \/ nb\.distance;/: 1.0 \/ (nb.distance * nb.distance);/|prelearn_test prelearn_validation_test
merge-foreign-sweep|sweeps/merge.cc|s/if \(s\.count != first\.count .{2} without_shard_fields\(s\.meta\) != common\) \{/if (s.count != first.count) {/|sweeps_test merge_shard_set_test
merge-repeated-index|sweeps/merge.cc|s/if \(ordered\[static_cast<size_t>\(s\.index\)\]\) \{/if (false) {/|sweeps_test merge_shard_set_test
merge-rows-unchecked|sweeps/merge.cc|s/if \(rows != s\.rows\) \{/if (false) {/|sweeps_test merge_shard_set_test fuzz_test
prelearn-build-frame|sweeps/prelearn_build.cc|s/rotation\(spec\.extract_iteration \* c\.walk\.turn_angle\)\.transpose\(\);/rotation(spec.extract_iteration * c.walk.turn_angle);/|prelearn_test
prelearn-build-iteration|sweeps/prelearn_build.cc|s/o\.stop_after_iterations = spec\.extract_iteration;/o.stop_after_iterations = spec.extract_iteration + 1;/|prelearn_test
work-dense-flops|sweeps/work_cost.cc|s/e\.flops = blocks \* 10\.0 \* block \* block \* block;/e.flops = blocks * 10.0 * block * block;/|cli_test|WorkEstimate.*
io-fnv-prime|io/checksum.h|s/hash_ \*= 0x100000001b3ULL;/hash_ *= 0x100000001b5ULL;/|sweeps_test|Checksum.*
io-model-turn-radians|io/model_json.cc|s/\{"turn_angle_deg", m\.turn_angle \* 180\.0 \/ M_PI\}/{"turn_angle_deg", m.turn_angle}/|cli_test|Cli.TheModelObjectStatesTheTurnInDegrees
boundary-kl-sagittal|sweeps/boundary.cc|s/m\.kl_sagittal = base\.kl_sagittal == base\.kl_lateral \? g : base\.kl_sagittal;/m.kl_sagittal = g;/|planar_boundary_test sweeps_test second_route_test
humanoid-a1-group|humanoid/mass_table.cc|s/removed\[row\.group\] \+= b->getMass\(\) - m;/removed[kTorso] += b->getMass() - m;/|humanoid_test
humanoid-a1-row-group|humanoid/mass_table.cc|s/\{"RLEG_HIP_Y", 2\.6, 0\.6, "r_uglut", kRightLeg\}/{"RLEG_HIP_Y", 2.6, 0.6, "r_uglut", kLeftLeg}/|humanoid_test
humanoid-a1-row-link|humanoid/mass_table.cc|s/\{"LLEG_ANKLE_R", 0\.4, 1\.4, "l_foot", kLeftLeg\}/{"LLEG_ANKLE_R", 0.4, 1.4, "l_talus", kLeftLeg}/|humanoid_test
humanoid-inertia-unscaled|humanoid/mass_table.cc|s/in\.setMoment\(in\.getMoment\(\) \* ratio\);/in.setMoment(in.getMoment() * (ratio > 0.0 ? 1.0 : ratio));/|humanoid_test
humanoid-mass-scale-ignored|humanoid/mass_table.cc|s/const double m = b->getMass\(\) \+ scale \* \(mass - b->getMass\(\)\);/const double m = b->getMass() + (scale > 0.0 ? 1.0 : scale) * (mass - b->getMass());/|humanoid_test
humanoid-moved-twice|humanoid/mass_table.cc|s/moved \+= 0\.5 \* std::abs/moved += std::abs/|humanoid_test
humanoid-model-gets-table|humanoid/humanoid_plant.cc|s/^    moved_ = apply_mass_table\(robot_, table, scale,/    apply_mass_table(model, table, scale, key); moved_ = apply_mass_table(robot_, table, scale,/|humanoid_walk_test
humanoid-contact-sign|humanoid/humanoid_plant.cc|s/if \(b && b->getBodyNodePtr\(\) == robot_\.foot\[s\]\) sign = -1\.0;/if (b \&\& b->getBodyNodePtr() == robot_.foot[s]) sign = 1.0;/|humanoid_walk_test
humanoid-cop-unweighted|humanoid/humanoid_plant.cc|s/moment\[s\] \+= c\.point \* f\.z\(\);/moment[s] += c.point;/|humanoid_walk_test
humanoid-push-moment|humanoid/humanoid_plant.cc|s/addExtForce\(external, sk\.getCOM\(\), false, false\)/addExtForce(external, Eigen::Vector3d::Zero(), true, true)/|humanoid_walk_test
humanoid-tilt-radians|humanoid/humanoid_plant.cc|s/base\.linear\(\)\(2, 2\), -1\.0, 1\.0\)\) \* 180\.0 \/ M_PI;/base.linear()(2, 2), -1.0, 1.0));/|humanoid_walk_test
humanoid-cfm-unset|humanoid/humanoid_plant.cc|s/^  dart::constraint::ContactConstraint::setConstraintForceMixing\(settings\.contact_cfm\);//|humanoid_walk_test
wbc-friction-edge|humanoid/whole_body_controller.cc|s/\(nz - g\.friction \* tx\)\.normalized\(\)/(nz + g.friction * tx).normalized()/|humanoid_test humanoid_walk_test
wbc-corner-moment|humanoid/whole_body_controller.cc|s/w << r\.cross\(u\), u;/w << u.cross(r), u;/|humanoid_test humanoid_walk_test
wbc-swing-damping-sign|humanoid/whole_body_controller.cc|s/g\.swing_damping \* \(v_d - j \* dq\)/g.swing_damping * (j * dq - v_d)/|humanoid_test humanoid_walk_test
wbc-weight-sign|humanoid/whole_body_controller.cc|s/targets\.force - model_\.mass \* sk\.getGravity\(\)/targets.force + model_.mass * sk.getGravity()/|humanoid_test humanoid_walk_test
wbc-heading-ignored|humanoid/whole_body_controller.cc|s/yaw_rotation\(targets\.heading\) \* pelvis/yaw_rotation(0.0) * pelvis/|humanoid_test humanoid_walk_test
wbc-stance-damping-sign|humanoid/whole_body_controller.cc|s/- g\.stance_damping \* \(j \* dq\);/+ g.stance_damping * (j * dq);/|humanoid_test humanoid_walk_test
wbc-posture-sign|humanoid/whole_body_controller.cc|s/g\.posture_stiffness \* \(q0_\.tail\(n - 6\) - q\.tail\(n - 6\)\)/g.posture_stiffness * (q.tail(n - 6) - q0_.tail(n - 6))/|humanoid_test humanoid_walk_test
wbc-limit-flag|humanoid/whole_body_controller.cc|s/command_\.torque_limited = command_\.torque_limited .{2} t != command_\.torque\[i\];/command_.torque_limited = false;/|humanoid_test humanoid_walk_test
foot-yaw-target|humanoid/foot_schedule.cc|s/target_yaw = ph\[j\]\.heading;/target_yaw = p.heading;/|humanoid_test
foot-yaw-rate|humanoid/foot_schedule.cc|s/m\.yaw_rate = db \* \(s\.yaw_to - s\.yaw_from\) \/ duration;/m.yaw_rate = db * (s.yaw_to - s.yaw_from);/|humanoid_test
nnls-step|humanoid/nnls.cc|s/alpha = std::min\(alpha, x\[i\] \/ \(x\[i\] - s\[i\]\)\);/alpha = std::min(alpha, s[i] \/ (x[i] - s[i]));/|humanoid_test
config-friction-fixed|humanoid/humanoid_config.cc|s/h\.robot\.friction = p\.real\("humanoid\.friction"\);/h.robot.friction = 0.8;/|humanoid_test
config-cfm-unread|humanoid/humanoid_config.cc|s/h\.contact_cfm = p\.real\("humanoid\.contact_cfm"\);//|humanoid_test humanoid_walk_test
EOF
)

matches() {  # whether the mutant id matches the command line (no arguments: every mutant)
  [ "$#" -eq 1 ] && return 0
  local id=$1 pattern
  shift
  for pattern in "$@"; do
    # shellcheck disable=SC2053
    [[ $id == $pattern ]] && return 0
  done
  return 1
}

mkdir -p "$SCRATCH" "$LOGS"
echo "copying $SRC to $COPY"
mkdir -p "$COPY"
# Only the files whose contents differ are copied, and they get a new modification time: tar
# would give every file the tree's own (older) time, and a copy built by an earlier run whose
# objects came from mutated files would then look up to date.
STAGE="$SCRATCH/stage"
rm -rf "$STAGE" && mkdir -p "$STAGE"
tar -C "$SRC" --exclude=./build --exclude=./.git -cf - . | tar -C "$STAGE" -xf -
(cd "$STAGE" && find . -type f) | while read -r f; do
  if ! cmp -s "$STAGE/$f" "$COPY/$f"; then
    mkdir -p "$(dirname "$COPY/$f")"
    cp "$STAGE/$f" "$COPY/$f"
  fi
done
# Files the tree no longer has leave the copy too (its build folder aside).
(cd "$COPY" && find . \( -path ./build -o -path "./${BUILD#"$COPY"/}" \) -prune -o -type f -print) |
  while read -r f; do
    [ -e "$STAGE/$f" ] || rm -f "$COPY/$f"
  done
rm -rf "$STAGE"

if [ "$DRY" = 1 ]; then
  while IFS='|' read -r id file expr suites filter; do
    [ -z "$id" ] && continue
    matches "$id" "$@" || continue
    target="$COPY/$file"
    if sed -E "$expr" "$target" | cmp -s - "$target"; then
      echo "NO-CHANGE $id"
    else
      echo "changes   $id: $(diff <(sed -E "$expr" "$target") "$target" | grep '^<' | head -1 | cut -c1-100)"
    fi
  done <<<"$MUTANTS"
  exit 0
fi

# The suites the selected mutants name (SCOPE=listed), for the baseline.
all_suites=""
while IFS='|' read -r id file expr suites filter; do
  [ -z "$id" ] && continue
  matches "$id" "$@" || continue
  all_suites="$all_suites $suites"
done <<<"$MUTANTS"
all_suites=$(echo "$all_suites" | tr ' ' '\n' | sed '/^$/d' | sort -u | paste -sd' ' -)

# Runs the test executables `$1` (names in $BUILD/tests) with the gtest filter `$2`, as ctest
# would (from $BUILD/tests); prints gtest's output, fails when one of them fails.
run_suites() {
  local suite status=0
  for suite in $1; do
    (cd "$BUILD/tests" && timeout 900 "./$suite" --gtest_filter="${2:-*}" --gtest_brief=1) || status=1
  done
  return $status
}

echo "baseline build in $BUILD (JOBS=$JOBS)"
# shellcheck disable=SC2086
cmake -S "$COPY" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DOILC_WERROR=ON $CMAKE_ARGS >/dev/null || exit 2
cmake --build "$BUILD" -j "$JOBS" >"$LOGS/baseline-build.log" 2>&1 || { echo "baseline does not build"; exit 2; }
if [ "$SCOPE" = listed ] && [ -n "$all_suites" ]; then
  run_suites "$all_suites" >"$LOGS/baseline-test.log" 2>&1
else
  # shellcheck disable=SC2086
  ctest --test-dir "$BUILD" -L unit $CTEST_ARGS >"$LOGS/baseline-test.log" 2>&1
fi || {
  echo "baseline tests fail: see $LOGS/baseline-test.log"
  exit 2
}

: >"$SCRATCH/results.txt"
while IFS='|' read -r id file expr suites filter; do
  [ -z "$id" ] && continue
  matches "$id" "$@" || continue
  target="$COPY/$file"
  cp "$target" "$target.orig"
  sed -E -i "$expr" "$target"
  listed=false
  build_targets=()
  if [ "$SCOPE" = listed ] && [ -n "$suites" ]; then
    listed=true
    # shellcheck disable=SC2206
    build_targets=(--target $suites)
  fi
  if cmp -s "$target" "$target.orig"; then
    verdict="NO-CHANGE"
  elif ! cmake --build "$BUILD" -j "$JOBS" "${build_targets[@]}" >"$LOGS/$id.build.log" 2>&1; then
    verdict="NO-BUILD"
  else
    if $listed; then
      run_suites "$suites" "$filter" >"$LOGS/$id.log" 2>&1
    else
      # shellcheck disable=SC2086
      ctest --test-dir "$BUILD" -L unit $CTEST_ARGS >"$LOGS/$id.log" 2>&1
    fi
    if [ $? -eq 0 ]; then
      verdict="SURVIVED"
    elif $listed; then
      failed=$(grep -o '^\[  FAILED  \] [A-Za-z0-9_./]*' "$LOGS/$id.log" | sed 's/^\[  FAILED  \] //' | sort -u)
      [ -z "$failed" ] && failed="(a crash or a timeout: see the log)"
      verdict="KILLED ($(echo "$failed" | wc -l) tests: $(echo "$failed" | head -3 | paste -sd, -))"
    else
      verdict="KILLED ($(grep -c ' - .*(Failed\|Timeout\|SEGFAULT\|Exception\|Subprocess aborted)' "$LOGS/$id.log") tests: $(grep -o '[0-9]* - [A-Za-z0-9_./]*' "$LOGS/$id.log" | head -3 | sed 's/^[0-9]* - //' | paste -sd, -))"
    fi
  fi
  mv "$target.orig" "$target"
  touch "$target"  # the next build recompiles the original
  printf '%-26s %-36s %s\n' "$id" "$file" "$verdict" | tee -a "$SCRATCH/results.txt"
done <<<"$MUTANTS"
cmake --build "$BUILD" -j "$JOBS" >/dev/null 2>&1  # leave the copy built as the original
echo "results: $SCRATCH/results.txt"
