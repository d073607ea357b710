# `make mutants` (tests/mutation.py): plausible bugs, planted one at a time in a copy of the
# project with a fresh numba cache; the unit tests named for each must fail ("killed").
# Each mutant: id, file, find (text that occurs exactly once in the file), replace, tests
# (pytest arguments: files, node ids, -k expressions), and, for a mutant that cannot change
# behaviour, equivalent: the reason (it is then listed, not run, and not counted).
# The first ones are bugs that once survived the whole test suite.

# ----------------------------------------------------------- the knowledge transfer predicate
- id: literal-predicate-ge
  file: predtransfer/core/predicates.py
  find: "return T_a_da > t_a and T_e_sa > t_e"
  replace: "return T_a_da > t_a and T_e_sa >= t_e"
  tests: [tests/unit/test_predicates.py, -k, boundaries]
- id: authors-code-predicate-le
  file: predtransfer/core/predicates.py
  find: "T_a_da >= 1 and 0 <= visits_s < t_e"
  replace: "T_a_da >= 1 and 0 <= visits_s <= t_e"
  tests: [tests/unit/test_predicates.py, -k, boundaries]
- id: novel-predicate-le
  file: predtransfer/core/predicates.py
  find: "return T_a_da > t_a and T_e_sa < t_e"
  replace: "return T_a_da > t_a and T_e_sa <= t_e"
  tests: [tests/unit/test_predicates.py, -k, boundaries]
- id: novel-predicate-t_a-ge
  file: predtransfer/core/predicates.py
  find: "return T_a_da > t_a and T_e_sa < t_e"
  replace: "return T_a_da >= t_a and T_e_sa < t_e"
  tests: [tests/unit/test_predicates.py, -k, boundaries]
- id: authors-code-quiet-steps-gt
  file: predtransfer/core/predicates.py
  find: "return t >= AUTHORS_CODE_QUIET_STEPS and"
  replace: "return t > AUTHORS_CODE_QUIET_STEPS and"
  tests: [tests/unit/test_predicates.py, -k, boundaries]
- id: authors-code-placement-is-a-visit
  file: predtransfer/core/predicates.py
  find: "T_a_da >= 1 and 0 <= visits_s < t_e"
  replace: "T_a_da >= 1 and visits_s < t_e"
  tests: [tests/unit/test_predicates.py, -k, boundaries]
- id: authors-counts-visits-by-departures
  file: predtransfer/core/algorithm.py
  find: "visits = by_arrivals if p.count_arrivals else by_departures"
  replace: "visits = by_departures"
  tests: [tests/integration/test_reference.py, -k, authors_counts]
- id: authors-counts-steps-per-task
  file: predtransfer/core/algorithm.py
  find: "return visits, agent_steps if p.quiet_from_agent else t"
  replace: "return visits, t"
  tests: [tests/integration/test_reference.py, -k, authors_counts]
- id: authors-rounding-of-the-change
  file: predtransfer/learners/predictor.py
  find: "by_position = round_position and env.ego.shape[0] == 0"
  replace: "by_position = False"
  tests: [tests/unit/test_grid.py, -k, rounds]

# ----------------------------------------------------------------------- statistics, claims
- id: bootstrap-90-percent
  file: predtransfer/analysis/statistics.py
  find: "CONFIDENCE = 0.95"
  replace: "CONFIDENCE = 0.90"
  tests: [tests/unit/test_statistics.py]
- id: e1-comparison-reversed
  file: predtransfer/analysis/claims.py
  find: 'pair(s, lo, hi, "final_cumulative_reward")'
  replace: 'pair(s, hi, lo, "final_cumulative_reward")'
  tests: [tests/unit/test_claims.py]
- id: e1-argmin
  file: predtransfer/analysis/claims.py
  find: "int(np.argmax(drops)) == 0"
  replace: "int(np.argmin(drops)) == 0"
  tests: [tests/unit/test_claims.py]
- id: e2-comparison-reversed
  file: predtransfer/analysis/claims.py
  find: 'pair(s, n, none, "convergence_step")'
  replace: 'pair(s, none, n, "convergence_step")'
  tests: [tests/unit/test_claims.py]
- id: e3-comparison-reversed
  file: predtransfer/analysis/claims.py
  find: 'pair(s, n, none, "cost_of_learning")'
  replace: 'pair(s, none, n, "cost_of_learning")'
  tests: [tests/unit/test_claims.py]
- id: e2-from-10-percent
  file: predtransfer/analysis/claims.py
  find: 'error_rate_of(n["variant"]) > 10'
  replace: 'error_rate_of(n["variant"]) >= 10'
  tests: [tests/unit/test_claims.py]
- id: verdict-rule-inverted
  file: predtransfer/analysis/statistics.py
  find: "return REPRODUCED if lo > 0 else NOT_REPRODUCED if hi < 0 else INCONCLUSIVE"
  replace: "return NOT_REPRODUCED if lo > 0 else REPRODUCED if hi < 0 else INCONCLUSIVE"
  tests: [tests/unit/test_claims.py]
- id: combine-all-instead-of-any
  file: predtransfer/analysis/claims.py
  find: "if any(v == NOT_REPRODUCED for v in verdicts):"
  replace: "if all(v == NOT_REPRODUCED for v in verdicts):"
  tests: [tests/unit/test_claims.py]
- id: no-benefit-by-the-lower-bound
  file: predtransfer/analysis/statistics.py
  find: 'verdict = REPRODUCED if hi < margin else'
  replace: 'verdict = REPRODUCED if lo < margin else'
  tests: [tests/unit/test_claims.py]
- id: no-benefit-holm-eases-a-benefit
  file: predtransfer/analysis/claims.py
  find: 't["verdict_holm"] = (INCONCLUSIVE if t["verdict"] == REPRODUCED and p >= ALPHA'
  replace: 't["verdict_holm"] = (INCONCLUSIVE if p >= ALPHA'
  tests: [tests/unit/test_claims.py]
- id: transfer-share-against-zero
  file: predtransfer/analysis/statistics.py
  find: 'if share["ci_low"] > minimum:'
  replace: 'if share["ci_low"] > 0:'
  tests: [tests/unit/test_claims.py]
- id: unbound-control-judged
  file: predtransfer/analysis/claims.py
  find: '"binds": bool(ratio >= EFFECT_SIZES["binding_minimum"])'
  replace: '"binds": True'
  tests: [tests/unit/test_claims.py]
- id: holm-not-applied
  file: predtransfer/analysis/statistics.py
  find: 'x["verdict_holm"] = x["verdict"] if p < ALPHA else INCONCLUSIVE'
  replace: 'x["verdict_holm"] = x["verdict"]'
  tests: [tests/unit/test_claims.py, -k, holm]
- id: halves-in-row-order
  file: predtransfer/analysis/statistics.py
  find: "np.array_split(d[np.argsort(seeds.to_numpy())], 2)"
  replace: "np.array_split(d, 2)"
  tests: [tests/unit/test_claims.py, -k, halves]
- id: r1-one-sided
  file: predtransfer/analysis/claims.py
  find: "if lo <= PAPER_ACCURACY <= hi else NOT_REPRODUCED"
  replace: "if lo <= PAPER_ACCURACY else NOT_REPRODUCED"
  tests: [tests/unit/test_claims.py]
- id: pairs-misaligned
  file: predtransfer/analysis/statistics.py
  find: "return seeds, [x[seeds].to_numpy() for x in by_seed]"
  replace: "return seeds, [by_seed[0][seeds].to_numpy()] + [x[seeds[::-1]].to_numpy() for x in by_seed[1:]]"
  tests: [tests/unit/test_claims.py]
- id: best-tau-lowest
  file: predtransfer/analysis/labels.py
  find: 'best = means[means.index.isin(g["variant"])].idxmax()'
  replace: 'best = means[means.index.isin(g["variant"])].idxmin()'
  tests: [tests/unit/test_claims.py]
- id: tau-on-scored-runs
  file: predtransfer/analysis/labels.py
  find: 'judged = g[tuning].assign(variant=g["variant"].str[len(TUNING):]) if tuning.any() else g'
  replace: 'judged = g'
  tests: [tests/unit/test_claims.py]
- id: sweep-cap-in-values-never-spent
  file: predtransfer/learners/model_based.py
  find: "spent += cap_values"
  replace: "spent += 0"
  tests: [tests/unit/test_sweeping.py, -k, cap]
- id: sweep-cap-in-values-finishes-the-state
  file: predtransfer/learners/model_based.py
  find: "if ek.total[u, b] > 0.0 and spent < max_backups:"
  replace: "if ek.total[u, b] > 0.0:"
  tests: [tests/unit/test_sweeping.py, -k, cap]
- id: matched-budget-not-less-the-sweep
  file: predtransfer/learners/model_based.py
  find: "ek.mb_credit[0] += p.matched_backups - spent"
  replace: "ek.mb_credit[0] += p.matched_backups"
  tests: [tests/unit/test_sweeping.py]
- id: matched-budget-draws-from-the-queue-alone
  file: predtransfer/learners/model_based.py
  find: "        if ek.size[0] == 0:\n            u = ek.mb_states"
  replace: "        if ek.size[0] == 0:\n            break\n            u = ek.mb_states"
  tests: [tests/unit/test_sweeping.py]
- id: retraction-leaves-the-reward-sums
  file: predtransfer/learners/model_based.py
  find: "            ek.reward_sum[s, a, j] -= ek.pred_reward_sum[s, a, j]\n"
  replace: ""
  tests: [tests/integration/test_reference.py, -k, "retracted and model_based"]
- id: counted-once-keeps-every-visit
  file: predtransfer/learners/model_based.py
  find: "(p.predicted_once and not real)"
  replace: "(p.predicted_once and real)"
  tests: [tests/integration/test_predicted_counts.py]
- id: lower-is-better-claim-unoriented
  file: predtransfer/studies/pairs.py
  find: "    return summary.assign(**{metric: -summary[metric].astype(float)})"
  replace: "    return summary"
  tests: [tests/unit/test_statistics.py, -k, lower]
- id: episodic-gain-ignores-the-time-limit
  file: predtransfer/core/optimality.py
  find: "        if terminal[s2] or k == time_limit:\n            return total / k"
  replace: "        if terminal[s2]:\n            return total / k"
  tests: [tests/unit/test_optimality.py, -k, episodic]
- id: transfer-share-over-scratch
  file: predtransfer/analysis/statistics.py
  find: "gains = np.column_stack([p - s, p - n])"
  replace: "gains = np.column_stack([p - s, s - n])"
  tests: [tests/unit/test_statistics.py]
- id: zero-crossing-strict
  file: predtransfer/core/metrics.py
  find: "after = np.nonzero(C[step_min:] >= 0)[0]"
  replace: "after = np.nonzero(C[step_min:] > 0)[0]"
  tests: [tests/unit/test_metrics.py, -k, metrics]
- id: convergence-first-outside
  file: predtransfer/core/metrics.py
  find: "for t in range(g.shape[0] - 1, -1, -1):"
  replace: "for t in range(g.shape[0]):"
  tests: [tests/unit/test_metrics.py, -k, metrics]
- id: convergence-largest-signed-gap
  file: predtransfer/core/metrics.py
  find: "largest = max(largest, abs(g[t]))"
  replace: "largest = max(largest, g[t])"
  tests: [tests/unit/test_metrics.py, -k, curve_loops]
- id: cumulative-skips-a-reward
  file: predtransfer/core/metrics.py
  find: "C[t + 1] = C[t] + rewards[t]"
  replace: "C[t + 1] = C[t] + rewards[t - 1]"
  tests: [tests/unit/test_metrics.py, -k, curve_loops]
- id: regression-tolerance-infinite
  file: tests/regression/curves.py
  find: "return abs(new - mean) <= TOLERANCE_SE * sd / np.sqrt(n) + FLOOR_REL * (1 + abs(mean))"
  replace: "return True"
  tests: [tests/regression/test_curves.py, -k, compare_rule]
- id: regression-se-times-sqrt-n
  file: tests/regression/curves.py
  find: "return abs(new - mean) <= TOLERANCE_SE * sd / np.sqrt(n) + FLOOR_REL * (1 + abs(mean))"
  replace: "return abs(new - mean) <= TOLERANCE_SE * sd * np.sqrt(n) + FLOOR_REL * (1 + abs(mean))"
  tests: [tests/regression/test_curves.py, -k, compare_rule]

# ---------------------------------------------------------------------------------- seeds
- id: every-seed-one-stream
  file: predtransfer/core/seeding.py
  find: "np.random.SeedSequence(root_seed, spawn_key=(seed,))"
  replace: "np.random.SeedSequence(root_seed, spawn_key=(0,))"
  tests: [tests/unit/test_store.py, -k, distinct_seeds]

# -------------------------------------------------------------- prioritized sweeping, model
- id: sweep-one-predecessor
  file: predtransfer/learners/model_based.py
  find: "for i in range(ek.n_preds[u]):"
  replace: "for i in range(min(ek.n_preds[u], 1)):"
  tests: [tests/integration/test_kernels.py, tests/unit/test_sweeping.py]
- id: sweep-predecessor-weight-from-the-first-successor
  file: predtransfer/learners/model_based.py
  find: "while ek.succ[p, b, k] != u:"
  replace: "while ek.succ[p, b, k] != u and False:"
  tests: [tests/integration/test_kernels.py, tests/unit/test_sweeping.py]
- id: sweep-passes-on-changes-within-theta
  file: predtransfer/learners/model_based.py
  find: "        if dv <= theta:\n            continue"
  replace: "        if dv <= 0.0:\n            continue"
  tests: [tests/integration/test_kernels.py, tests/unit/test_sweeping.py]
- id: sweep-queues-below-theta
  file: predtransfer/learners/model_based.py
  find: "if dv * w > theta:"
  replace: "if dv * w > 0.0:"
  tests: [tests/integration/test_kernels.py, tests/unit/test_sweeping.py]
- id: sweep-budget-off-by-one
  file: predtransfer/learners/model_based.py
  find: "while spent < max_backups and"
  replace: "while spent <= max_backups and"
  tests: [tests/integration/test_kernels.py, tests/unit/test_sweeping.py]
- id: sweep-weight-inverted
  file: predtransfer/learners/model_based.py
  find: "if weight == WEIGHT_PROBABILITY:"
  replace: "if weight != WEIGHT_PROBABILITY:"
  tests: [tests/integration/test_kernels.py, tests/unit/test_sweeping.py]
- id: model-keeps-last-reward
  file: predtransfer/learners/model_based.py
  find: "ek.reward_sum[s, a, k] += r"
  replace: "ek.reward_sum[s, a, k] = r"
  tests: [tests/integration/test_reference.py, -k, "model_based and (no_transfer- or novel)"]
- id: backup-divides-by-successors
  file: predtransfer/learners/model_based.py
  find: "ek.Q[s, a] = q / ek.total[s, a]"
  replace: "ek.Q[s, a] = q / ek.n_succ[s, a]"
  tests: [tests/integration/test_reference.py, -k, "model_based and no_transfer-"]
- id: heap-sift-up-inverted
  file: predtransfer/learners/model_based.py
  find: "if ek.prio[ek.heap[parent]] >= ek.prio[ek.heap[i]]:"
  replace: "if ek.prio[ek.heap[parent]] <= ek.prio[ek.heap[i]]:"
  tests: [tests/unit/test_sweeping.py, -k, queue]
- id: queue-lowers-priority
  file: predtransfer/learners/model_based.py
  find: "elif priority > ek.prio[s]:"
  replace: "elif priority < ek.prio[s]:"
  tests: [tests/unit/test_sweeping.py, -k, queue]
- id: queue-pop-leaves-the-last-state-queued
  file: predtransfer/learners/model_based.py
  find: "    ek.pos[last] = 0\n    ek.pos[top] = -1"
  replace: "    ek.pos[top] = -1\n    ek.pos[last] = 0"
  tests: [tests/unit/test_sweeping.py, -k, queue]
- id: heap-sift-down-prefers-right-on-ties
  file: predtransfer/learners/model_based.py
  find: "if left + 1 < n and ek.prio[ek.heap[left + 1]] > ek.prio[ek.heap[left]]:"
  replace: "if left + 1 < n and ek.prio[ek.heap[left + 1]] >= ek.prio[ek.heap[left]]:"
  tests: [tests/integration/test_kernels.py, tests/unit/test_sweeping.py]
  equivalent: >-
    changes only which of two equal priorities is popped first; the queue's one promise is the
    highest priority first (the reference agent uses the same queue, so it cannot tell)
- id: dyna-q-plans-on-the-first-pair-only
  file: predtransfer/learners/dyna_q.py
  find: "pair = ek.dyna_pairs[int(np.random.random() * ek.dyna_n[0])]"
  replace: "pair = ek.dyna_pairs[int(np.random.random() * (ek.dyna_n[0] - 1))]"
  tests: [tests/unit/test_dyna_q.py]
- id: dyna-q-plans-after-predicted-transitions
  file: predtransfer/learners/dyna_q.py
  find: "    if not real:"
  replace: "    if False:"
  tests: [tests/unit/test_dyna_q.py]
- id: predicted-transition-never-sweeps
  file: predtransfer/learners/model_based.py
  find: "    n = refresh(env, ek, p, s, a, real or p.predicted_sweep)"
  replace: "    n = refresh(env, ek, p, s, a, real)"
  tests: [tests/unit/test_sweeping.py, -k, predicted_sweep]
- id: predicted-transition-always-sweeps
  file: predtransfer/learners/model_based.py
  find: "    n = refresh(env, ek, p, s, a, real or p.predicted_sweep)"
  replace: "    return refresh(env, ek, p, s, a, True)"
  tests: [tests/integration/test_reference.py, -k, "model_based and backup_only"]
- id: latest-model-keeps-old-counts
  file: predtransfer/learners/model_based.py
  find: "            ek.count[s, a, j] = 0.0"
  replace: "            ek.count[s, a, j] = ek.count[s, a, j]"
  tests: [tests/unit/test_sweeping.py, -k, latest]
- id: latest-model-keeps-old-rewards
  file: predtransfer/learners/model_based.py
  find: "            ek.reward_sum[s, a, j] = 0.0"
  replace: "            ek.reward_sum[s, a, j] = ek.reward_sum[s, a, j]"
  tests: [tests/integration/test_reference.py, -k, "model_based and latest"]
- id: goal-restart-stays-at-goal
  file: predtransfer/envs/grid/env.py
  find: "next_state[next_state == grid.goal[1] * w + grid.goal[0]] = sy * w + sx"
  replace: "next_state[next_state == grid.goal[1] * w + grid.goal[0]] = grid.goal[1] * w + grid.goal[0]"
  tests: [tests/unit/test_grid.py]

# --------------------------------------------------------------------- Algorithm 1, learners
- id: q-update-bootstraps-from-s
  file: predtransfer/learners/q_learning.py
  find: "r + gamma * state_value(Q, terminal, s2) - Q[s, a]"
  replace: "r + gamma * state_value(Q, terminal, s) - Q[s, a]"
  tests: [tests/integration/test_reference.py, -k, "q_learning and no_transfer-"]
- id: goal-not-absorbing
  file: predtransfer/learners/q_learning.py
  find: "    if terminal[s]:\n        return 0.0"
  replace: "    if terminal[s] and False:\n        return 0.0"
  tests: [tests/integration/test_kernels.py, tests/unit/test_sweeping.py, -k, value_iteration]
- id: ties-never-last
  file: predtransfer/learners/q_learning.py
  find: "k = int(np.random.random() * n_ties)"
  replace: "k = int(np.random.random() * (n_ties - 1))"
  tests: [tests/integration/test_reference.py, -k, "q_learning and no_transfer-"]
- id: exploration-never-last-action
  file: predtransfer/learners/q_learning.py
  find: "return int(np.random.random() * Q.shape[1])"
  replace: "return int(np.random.random() * (Q.shape[1] - 1))"
  tests: [tests/integration/test_reference.py, -k, "q_learning and no_transfer-"]
- id: wrong-gamma
  file: predtransfer/learners/q_learning.py
  find: "q_update(ek.Q, env.terminal, s, a, s2, r, p.alpha, p.gamma)"
  replace: "q_update(ek.Q, env.terminal, s, a, s2, r, p.alpha, 0.95 * p.gamma)"
  tests: [tests/integration/test_reference.py, -k, "q_learning and no_transfer-"]
- id: experience-counted-at-successor
  file: predtransfer/core/algorithm.py
  find: "    ek.T_e[s, a] += 1"
  replace: "    ek.T_e[s2, a] += 1"
  tests: [tests/integration/test_algorithm.py, -k, per_step]
- id: shared-features-one-visit-too-many
  file: predtransfer/core/algorithm.py
  find: "if ek.visits[s] < p.sf_visits and"
  replace: "if ek.visits[s] <= p.sf_visits and"
  tests: [tests/integration/test_reference.py, -k, shared_features-q]
- id: shared-features-goal-not-terminal
  file: predtransfer/core/methods.py
  find: "    if terminal[s2]:\n        target = r"
  replace: "    if False:\n        target = r"
  tests: [tests/integration/test_reference.py, -k, shared_features_absorbing_goal-q]
- id: abstract-policy-probability-inverted
  file: predtransfer/core/methods.py
  find: "if np.random.random() >= (tau - t) / tau:"
  replace: "if np.random.random() >= t / tau:"
  tests: [tests/integration/test_reference.py, -k, abstract_policy-q]
- id: abstract-policy-draws-without-a-set
  file: predtransfer/core/methods.py
  find: "    if t >= tau:\n        return -1\n    n = 0"
  replace: "    if t >= tau:\n        return -1\n    np.random.random()\n    n = 0"
  tests: [tests/integration/test_pipeline.py, -k, abstract_policy_trains_once]
- id: no-transfer-trains
  file: predtransfer/run/conditions.py
  find: "return 0 if method in CONTROLS or method == \"no_transfer\" else train_steps"
  replace: "return 0 if method in CONTROLS else train_steps"
  tests: [tests/integration/test_pipeline.py, -k, no_transfer_reads_nothing]
- id: abstract-policy-learns-unvisited
  file: predtransfer/core/methods.py
  find: "if visits[s] == 0 or terminal[s]:"
  replace: "if terminal[s]:"
  tests: [tests/integration/test_reference.py, -k, abstract_policy-q]

# ------------------------------------------------------------------------------ predictors
- id: predictor-rates-swapped
  file: predtransfer/learners/predictor.py
  find: "rate = 1.0 / ak.T_a[i] if sample_mean else alpha"
  replace: "rate = alpha if sample_mean else 1.0 / ak.T_a[i]"
  tests: [tests/integration/test_reference.py, -k, "q_learning and (novel or sample_mean)"]
- id: prediction-clipped-one-beyond
  file: predtransfer/learners/predictor.py
  find: "        elif c >= n:\n            c = n - 1"
  replace: "        elif c > n:\n            c = n"
  tests: [tests/unit/test_robot.py, -k, clipped]
- id: prediction-truncated-not-rounded
  file: predtransfer/learners/predictor.py
  find: "scratch[j] = int(np.rint(ak.delta[i, j]))"
  replace: "scratch[j] = int(ak.delta[i, j])"
  tests: [tests/integration/test_reference.py, -k, "q_learning and novel"]
- id: heading-change-not-shortest
  file: predtransfer/learners/predictor.py
  find: "change = (change + n // 2) % n - n // 2"
  replace: "change = change % n"
  tests: [tests/integration/test_robot.py, -k, absorbing]
- id: noise-box-one-short
  file: predtransfer/learners/predictor.py
  find: "low + int(np.random.random() * (high - low + 1))"
  replace: "low + int(np.random.random() * (high - low))"
  tests: [tests/integration/test_reference.py, -k, noisy_prediction-q]
- id: noise-rate-inverted
  file: predtransfer/learners/predictor.py
  find: "if error_rate > 0.0 and np.random.random() < error_rate:"
  replace: "if error_rate > 0.0 and np.random.random() > error_rate:"
  tests: [tests/integration/test_algorithm.py, -k, noisy]

# ----------------------------------------------------------------------- robot and network
- id: robot-trains-on-absorbing-state
  file: predtransfer/envs/robot/domain.py
  find: "observe(env, ek, ak, p, s, d, a, s2, s_seen, d2, r, counters)"
  replace: "observe(env, ek, ak, p, s, d, a, s2, s2, d2, r, counters)"
  tests: [tests/integration/test_robot.py, -k, absorbing]
- id: robot-accuracy-ignores-reward
  file: predtransfer/envs/robot/domain.py
  find: "right = pose and abs(r_hat - r) <= self.tolerance"
  replace: "right = pose"
  tests: [tests/integration/test_robot.py, -k, accuracy]
- id: ranges-from-the-centre
  file: predtransfer/envs/robot/env.py
  find: "max(alpha * reach - r, 0.0)"
  replace: "max(alpha * reach, 0.0)"
  tests: [tests/unit/test_robot.py, -k, hand_computed]
- id: mlp-never-retrains
  file: predtransfer/learners/mlp.py
  find: "if ak.mlp_count[0] % retrain_every == 0:"
  replace: "if False:"
  tests: [tests/unit/test_network.py, -k, predictor_learns]
- id: hop-cost-complement
  file: predtransfer/envs/network/env.py
  find: "return 1.0 - np.random.random() ** (1.0 / beta)"
  replace: "return np.random.random() ** (1.0 / beta)"
  tests: [tests/unit/test_network.py, -k, hop_costs]

# ------------------------------------------------------------ the grid world, the protocol
- id: predicted-update-of-the-predicted-state
  file: predtransfer/core/algorithm.py
  find: "update_learner(env, ek, p, learner, s, a, s_hat, r_hat, False, -1, counters)"
  replace: "update_learner(env, ek, p, learner, s_hat, a, s_hat, r_hat, False, -1, counters)"
  tests: [tests/integration/test_reference.py, -k, "q_learning and novel"]
- id: walls-walked-through
  file: predtransfer/envs/grid/env.py
  find: "                    next_state[s, k] = s\n"
  replace: "                    next_state[s, k] = (y + dy) * w + (x + dx)\n"
  tests: [tests/unit/test_grid.py]
- id: outside-the-map-is-open
  file: predtransfer/envs/grid/env.py
  find: "    return WALL  # outside"
  replace: "    return OPEN  # outside"
  tests: [tests/unit/test_grid.py]
- id: fig6-trains-with-the-oracle
  file: predtransfer/run/runner.py
  find: "p_train = (alg.Params(**conditions.shaping_params(p._replace(oracle=False)._asdict()))\n               if p.oracle\n               else p)"
  replace: "p_train = p"
  tests: [tests/integration/test_pipeline.py, -k, fig6_agents]
- id: thinned-curve-loses-its-minimum
  file: predtransfer/core/metrics.py
  find: '            [m["step_of_minimum"]]]'
  replace: "            []]"
  tests: [tests/unit/test_metrics.py, -k, thinned]

# ------------------------------------------------------------ the map generator, the bootstrap
- id: generator-ignores-lava-free
  file: predtransfer/envs/grid/generate.py
  find: "if spec.lava_free and not nx.has_path(_graph(cells, True), start, goal):"
  replace: "if False:"
  tests: [tests/unit/test_generate.py]
- id: generator-goal-unchecked
  file: predtransfer/envs/grid/generate.py
  find: "if not nx.has_path(_graph(cells, False), start, goal):"
  replace: "if False:"
  tests: [tests/unit/test_generate.py]
- id: bootstrap-quantiles-too-narrow
  file: predtransfer/analysis/statistics.py
  find: "lo, hi = np.quantile(bootstrap_means(values, n_boot, seed), [alpha, 1 - alpha], axis=0)"
  replace: "lo, hi = np.quantile(bootstrap_means(values, n_boot, seed), [2 * alpha, 1 - 2 * alpha], axis=0)"
  tests: [tests/unit/test_statistics.py]

# ------------------------------------------------------------------------------ MiniGrid
- id: minigrid-sideways-sign
  file: predtransfer/learners/predictor.py
  find: "change = dx * fx + dy * fy if j == env.ego[0] else dy * fx - dx * fy"
  replace: "change = dx * fx + dy * fy if j == env.ego[0] else dx * fy - dy * fx"
  tests: [tests/unit/test_minigrid.py, -k, by_hand]
- id: minigrid-predict-unrotated
  file: predtransfer/learners/predictor.py
  find: "scratch[xv] = forward * fx - side * fy"
  replace: "scratch[xv] = forward"
  tests: [tests/unit/test_minigrid.py, -k, by_hand]
- id: minigrid-truncation-late
  file: predtransfer/core/algorithm.py
  find: "truncated = k == env.time_limit  # never when time_limit is 0"
  replace: "truncated = k == env.time_limit + 1"
  tests: [tests/integration/test_minigrid.py, -k, kernel_episodes]
- id: minigrid-decay-before-step
  file: predtransfer/core/algorithm.py
  find: "r = r - env.success_decay * (k / env.time_limit)  # MiniGrid's own expression"
  replace: "r = r - env.success_decay * ((k - 1) / env.time_limit)"
  tests: [tests/integration/test_minigrid.py, tests/unit/test_minigrid.py, -k, "kernel_episodes and native"]
- id: minigrid-native-lava-not-terminal
  file: predtransfer/envs/minigrid/env.py
  find: "ends = ahead == GOAL or (ahead == LAVA and native)"
  replace: "ends = ahead == GOAL"
  tests: [tests/integration/test_minigrid.py, tests/unit/test_minigrid.py, -k, "real_environment and native"]
- id: minigrid-left-cell-mirrored
  file: predtransfer/envs/minigrid/env.py
  find: "left = _cell(cells, x + fy, y - fx)"
  replace: "left = _cell(cells, x - fy, y + fx)"
  tests: [tests/unit/test_minigrid.py, -k, "tables_equal and nodeath"]

# ------------------------------------------------------------------- the confident predicate
- id: confident-bound-not-squared
  file: predtransfer/core/predicates.py
  find: "return x > 0.0 and 2.0 * n * x * x > union"
  replace: "return x > 0.0 and 2.0 * n * x > union"
  tests: [tests/integration/test_confident_predicate.py, tests/unit/test_config.py, tests/unit/test_predicates.py]
- id: confident-validation-first-try-only
  file: predtransfer/core/algorithm.py
  find: "    if confident and method == PREDICTION and ek.pred_s[s, a] >= 0:"
  replace: "    if confident and method == PREDICTION and ek.pred_s[s, a] >= 0 and ek.T_e[s, a] == 0:"
  tests: [tests/integration/test_confident_predicate.py, -k, q_learning_checks]
- id: confident-prediction-not-reset
  file: predtransfer/core/algorithm.py
  find: "        ek.pred_s[s, a] = -1\n"
  replace: "\n"
  tests: [tests/integration/test_confident_predicate.py, -k, q_learning_checks]
- id: confident-no-retraction
  file: predtransfer/core/algorithm.py
  find: "        learners.forget(ek, learner, s, a)"
  replace: "        pass"
  tests: [tests/integration/test_confident_predicate.py, -k, "model_based"]
- id: confident-distrust-ignored
  file: predtransfer/core/predicates.py
  find: "    return known if tried < p.t_e and distrusted == 0 else -1"
  replace: "    return known if tried < p.t_e else -1"
  tests: [tests/integration/test_confident_predicate.py, -k, q_learning_checks]

# ------------------------------------------------------- runs copied from other results folders
- id: copy-any-commit
  file: predtransfer/run/store.py
  find: "    if made_by != commit:\n        return False\n"
  replace: ""
  tests: [tests/integration/test_store.py, -k, not_copied_unless]
- id: copy-unchecked
  file: predtransfer/run/store.py
  find: "        if any(_digest_of(data) != expected.get(name) for name, data in blobs.items()):\n            return False\n"
  replace: ""
  tests: [tests/integration/test_store.py, -k, not_copied_unless]
- id: pilots-are-a-barrier
  file: predtransfer/run/runner.py
  find: "        yield from stream(_calls(self.ordered(tasks, held), self.budgets, commit, paths))"
  replace: "        yield from stream(_calls(tasks[:len(self.tasks)], self.budgets, commit, paths))\n        yield from stream(_calls(tasks[len(self.tasks):], self.budgets, commit, paths))"
  tests: [tests/integration/test_backends.py, -k, controls_wait]
- id: controls-go-before-their-budget
  file: predtransfer/run/runner.py
  find: "            if key is None or self.budgets[key] is not None:"
  replace: "            if True:"
  tests: [tests/integration/test_backends.py, -k, controls_wait]
- id: eta-costs-a-new-kind-at-the-pooled-ratio
  file: predtransfer/run/runner.py
  find: "        typical = float(np.median(list(ratios.values())))"
  replace: "        typical = measured / sum(self.expected.values())"
  tests: [tests/unit/test_store.py, -k, median]
- id: parquet-nan-stored-as-a-value
  file: predtransfer/run/store.py
  find: "type=f.type, from_pandas=True)"
  replace: "type=f.type, from_pandas=False)"
  tests: [tests/unit/test_store.py, -k, bytes]
- id: copy-from-dirty-checkout
  file: predtransfer/run/runner.py
  find: "commit == \"unknown\" or commit.endswith(\"-dirty\")"
  replace: "commit == \"unknown\""
  tests: [tests/integration/test_store.py, -k, not_copied_unless]
- id: rows-cache-one-entry
  file: predtransfer/run/store.py
  find: "ROWS_CACHE_ENTRIES = 16"
  replace: "ROWS_CACHE_ENTRIES = 1"
  tests: [tests/integration/test_store.py, -k, rows_cache]
- id: rows-cache-forgets-use
  file: predtransfer/run/store.py
  find: "            _mark_used(directory, kind, key_path)\n            return pd.read_parquet"
  replace: "            return pd.read_parquet"
  tests: [tests/integration/test_store.py, -k, rows_cache]
- id: schema-open-bound-closed
  file: predtransfer/schema.py
  find: "        need(value > lo if lo_open else value >= lo, where,"
  replace: "        need(value >= lo, where,"
  tests: [tests/unit/test_config.py]
- id: schema-unknown-key-passes
  file: predtransfer/schema.py
  find: "            raise unknown_key(f\"{path}.{name}\" if path else name, name, fields)"
  replace: "            pass"
  tests: [tests/unit/test_config.py]
- id: schema-list-items-unchecked
  file: predtransfer/schema.py
  find: "            _check_scalar(item, args[0] if args else typing.Any, item_meta, where)"
  replace: "            pass"
  tests: [tests/unit/test_config.py]

# ------------------------------------------------------------------ the optimum as yardstick
- id: gain-cycle-from-the-start
  file: predtransfer/core/optimality.py
  find: "return (total - reward_before[first_visit[s]]) / (t - first_visit[s])"
  replace: "return total / t"
  tests: [tests/unit/test_optimality.py, -k, gain]
- id: epsilon-optimal-strict
  file: predtransfer/core/metrics.py
  find: "outside = np.nonzero(gaps > epsilon)[0]"
  replace: "outside = np.nonzero(gaps >= epsilon)[0]"
  tests: [tests/unit/test_metrics.py, -k, epsilon]
- id: snapshot-before-learning
  file: predtransfer/core/algorithm.py
  find: "while c < snap_at.shape[0] and snap_at[c] == t + 1:"
  replace: "while c < snap_at.shape[0] and snap_at[c] == t + 2:"
  tests: [tests/integration/test_kernels.py, -k, checkpoints]
- id: greedy-actions-last-of-ties
  file: predtransfer/core/algorithm.py
  find: "            if Q[s, a] > Q[s, best]:\n                best = a\n        out[s] = best"
  replace: "            if Q[s, a] >= Q[s, best]:\n                best = a\n        out[s] = best"
  tests: [tests/unit/test_optimality.py, -k, greedy_actions]

# ------------------------------------------------------- the authors' program as an oracle
- id: authors-no-difference-test-ignored
  file: predtransfer/analysis/authors.py
  find: "out[\"verdict\"] = [DIFFERENT if ph < ALPHA_DIFFERENCE else EQUIVALENT if p < ALPHA"
  replace: "out[\"verdict\"] = [EQUIVALENT if p < ALPHA"
  tests: [tests/unit/test_authors.py]
- id: authors-margin-of-the-metrics-mean
  file: predtransfer/analysis/authors.py
  find: "abs(means.loc[(learner, METHODS[1]), metric]"
  replace: "abs(0 * means.loc[(learner, METHODS[1]), metric]"
  tests: [tests/unit/test_authors.py]
- id: too-few-seeds-ignored
  file: predtransfer/analysis/statistics.py
  find: "if len(x) < min_seeds:"
  replace: "if len(x) < 2:"
  tests: [tests/unit/test_statistics.py, tests/unit/test_claims.py]
- id: no-evidence-one-side
  file: predtransfer/analysis/statistics.py
  find: "if np.all(x == x[0]) and np.all(y == x[0]):"
  replace: "if np.all(x == x[0]):"
  tests: [tests/unit/test_statistics.py, tests/unit/test_claims.py]
- id: generator-overwrites
  file: predtransfer/envs/grid/generate.py
  find: "if path.exists() and not force:"
  replace: "if False:"
  tests: [tests/unit/test_generate.py]
- id: improvement-ties-win
  file: predtransfer/analysis/statistics.py
  find: "    return gt + eq / 2"
  replace: "    return gt + eq"
  tests: [tests/unit/test_statistics.py]
- id: pooled-unstratified
  file: predtransfer/analysis/statistics.py
  find: "    return [t[rng.integers(0, len(t), (n_boot, len(t)))] for t in tasks]"
  replace: "    every = np.concatenate(tasks)\n    return [every[rng.integers(0, len(every), (n_boot, len(t)))] for t in tasks]"
  tests: [tests/unit/test_statistics.py]

# ------------------------------------------------------------------ prediction as a prior
- id: prior-added-not-replaced
  file: predtransfer/learners/model_based.py
  find: "        retract_predicted(ek, s, a)\n    counted = 0.0"
  replace: "        pass\n    counted = 0.0"
  tests: [tests/integration/test_prior.py]
- id: prior-weights-uniform
  file: predtransfer/learners/model_based.py
  find: "w = p.prior_kappa * counts[k] / counted"
  replace: "w = p.prior_kappa / n"
  tests: [tests/integration/test_prior.py]
- id: prior-median-upper
  file: predtransfer/learners/predictor.py
  find: "return x[(n - 1) // 2]"
  replace: "return x[n // 2]"
  tests: [tests/integration/test_prior.py, -k, median]
- id: prior-median-of-every-sample
  file: predtransfer/learners/predictor.py
  find: "n = min(ak.rew_n[i], REWARD_SAMPLES)"
  replace: "n = min(ak.rew_n[i], REWARD_SAMPLES)\n    n = REWARD_SAMPLES if n > 0 else 0"
  tests: [tests/integration/test_prior.py, -k, median]
- id: prior-mode-last-of-ties
  file: predtransfer/learners/predictor.py
  find: "if ak.prior_c[k] > ak.prior_c[mode]:"
  replace: "if ak.prior_c[k] >= ak.prior_c[mode]:"
  tests: [tests/integration/test_prior.py, -k, most_frequent]
- id: prior-reward-the-outcome-mean
  file: predtransfer/learners/predictor.py
  find: "    return n, prior_mode(ak, n), reward_median(ak, i)"
  replace: "    return n, prior_mode(ak, n), ak.r_hat[i]"
  tests: [tests/integration/test_prior.py, -k, mis_sensed]
- id: prior-outcomes-not-counted
  file: predtransfer/core/algorithm.py
  find: "pred.record_outcome(ak, i, r_rec)"
  replace: "pass"
  tests: [tests/integration/test_reference.py, -k, prediction_prior and not latest]
- id: point-prior-left-unset
  file: predtransfer/core/algorithm.py
  find: "n = pred.point_prior(ak, s_hat, r_hat)"
  replace: "n = 0"
  tests: [tests/integration/test_reference.py, -k, noisy_prediction_prior]
- id: prior-also-a-predicted-transition
  file: predtransfer/core/algorithm.py
  find: "            else:\n                if confident:\n                    ek.pred_s[s, a] = s_hat"
  replace: "            if True:\n                if confident:\n                    ek.pred_s[s, a] = s_hat"
  tests: [tests/integration/test_reference.py, -k, prior]
- id: prior-t_e-as-configured
  file: predtransfer/run/conditions.py
  find: "t_e=1 if prior else int(me.prediction.t_e[learner]),"
  replace: "t_e=int(me.prediction.t_e[learner]),"
  tests: [tests/integration/test_prior.py, -k, config]
# the kwik known-ness (core/predicates.py): contradictions, n_known, the exact bound, its
# validation, and the config that selects it
- id: kwik-contradiction-not-counted
  file: predtransfer/core/predicates.py
  find: "            ak.contradictions[i] += 1"
  replace: "            pass"
  tests: [tests/integration/test_confident_predicate.py, -k, kwik]
- id: kwik-known-after-one-outcome
  file: predtransfer/core/predicates.py
  find: "sure = ak.T_a[i] >= p.n_known"
  replace: "sure = ak.T_a[i] >= 1"
  tests: [tests/integration/test_confident_predicate.py, -k, kwik_known]
- id: kwik-union-bound-after-contradiction
  file: predtransfer/core/predicates.py
  find: "sure = mode >= 0 and majority_shown(ak.out_count[i, mode], ak.T_a[i], p.conf_delta)"
  replace: "sure = mode >= 0 and knows(ak.out_count[i, mode], ak.T_a[i], union)"
  tests: [tests/integration/test_confident_predicate.py, -k, kwik_known]
- id: majority-one-tail-at-delta
  file: predtransfer/core/predicates.py
  find: "    half = 0.5 * delta"
  replace: "    half = delta"
  tests: [tests/unit/test_predicates.py, -k, majority]
- id: majority-stops-on-the-next-term-alone
  file: predtransfer/core/predicates.py
  find: "if total + term * ratio / (1.0 - ratio) < half:"
  replace: "if total + term * ratio < half:"
  tests: [tests/unit/test_predicates.py, -k, majority]
- id: kwik-validation-by-wilson
  file: predtransfer/core/predicates.py
  find: "        return not majority_shown(checks - errors, checks, p.conf_delta)"
  replace: "        return wilson_lower(errors, checks, Z95) > p.val_epsilon"
  tests: [tests/integration/test_confident_predicate.py, -k, kwik_validation]
- id: kwik-not-selected-by-the-config
  file: predtransfer/run/conditions.py
  find: "knownness=KNOWNNESS[me.prediction.knownness],"
  replace: "knownness=0,"
  tests: [tests/unit/test_config.py, -k, kwik]

# ------------------------------------------------------------------ numba's cache, shared
- id: compile-outside-the-lock
  file: predtransfer/jit.py
  find: "dispatcher.compile(sig)  # loads from the cache if another process saved it"
  replace: "pass"
  tests: [tests/cli/test_cache.py, -k, two_processes]
- id: log-rank-direction-flipped
  file: predtransfer/analysis/statistics.py
  find: "return p, INCONCLUSIVE if p >= ALPHA else REPRODUCED if excess < 0 else NOT_REPRODUCED"
  replace: "return p, INCONCLUSIVE if p >= ALPHA else REPRODUCED if excess > 0 else NOT_REPRODUCED"
  tests: [tests/unit/test_statistics.py]
- id: censored-runs-as-events
  file: predtransfer/analysis/statistics.py
  find: "        sf = SurvfuncRight(np.asarray(times, float), np.asarray(events, float))"
  replace: "        sf = SurvfuncRight(np.asarray(times, float), np.ones(len(times)))"
  tests: [tests/unit/test_statistics.py]
- id: log-spacing-from-the-first-step
  file: predtransfer/core/metrics.py
  find: "at = np.geomspace(max(1.0, LOG_FIRST * n_steps), n_steps, n_checkpoints)"
  replace: "at = np.geomspace(1.0, n_steps, n_checkpoints)"
  tests: [tests/unit/test_metrics.py]
- id: mirrored-actions-not-applied
  file: predtransfer/envs/grid/domain.py
  find: "    env = _compile(cond, cond[\"train_map\"], cond[\"env\"].get(\"train_actions\", \"same\"))"
  replace: "    env = _compile(cond, cond[\"train_map\"])"
  tests: [tests/integration/test_studies.py, -k, dose]

# ---------------------------------------------------- each method's own values, and their tuning
- id: per-method-pilot-under-the-controls-values
  file: predtransfer/run/conditions.py
  find: "pilot_cfg = _plain_config(cfg, base, learner, \"prediction\")"
  replace: "pilot_cfg = own"
  tests: [tests/unit/test_conditions.py, -k, own_values]
- id: tuning-drops-the-papers-values
  file: predtransfer/studies/tuning.py
  find: "for p in [paper, *(rest[i] for i in drawn)]]"
  replace: "for p in [*(rest[i] for i in drawn), paper][1:]]"
  tests: [tests/unit/test_tuning.py]
- id: shared-features-on-arrival-at-every-early-arrival
  file: predtransfer/core/algorithm.py
  find: "p.sf_on_arrival and ek.arrivals[s2] < p.sf_visits"
  replace: "p.sf_on_arrival and ek.arrivals[s2] <= p.sf_visits"
  tests: [tests/integration/test_reference.py, -k, on_arrival]

# ------------------------------------------------------------------------ stochastic tasks
- id: draw-outcome-from-the-second
  file: predtransfer/core/algorithm.py
  find: "        for j in range(lo, hi - 1):\n            acc += env.succ_prob[j]"
  replace: "        for j in range(lo + 1, hi - 1):\n            acc += env.succ_prob[j]"
  tests: [tests/integration/test_reference.py, -k, "stochastic and q_learning-no_transfer"]
- id: draw-start-never
  file: predtransfer/core/algorithm.py
  find: "    n = env.start_states.shape[0]\n    if n > 1:"
  replace: "    n = env.start_states.shape[0]\n    if n > 99:"
  tests: [tests/integration/test_reference.py, -k, "stochastic and q_learning-no_transfer"]
- id: chain-gain-forgets-the-start-mass
  file: predtransfer/core/optimality.py
  find: "    mass = np.where(in_closed, x0, 0.0)"
  replace: "    mass = np.where(in_closed, 0.0, 0.0)"
  tests: [tests/unit/test_optimality.py, -k, "start_distribution or two_loops"]
- id: expected-value-iteration-ignores-probabilities
  file: predtransfer/core/optimality.py
  find: "                    q += prob[j] * (reward[j] + (0.0 if terminal[s2] else gamma * V[s2]))"
  replace: "                    q += (reward[j] + (0.0 if terminal[s2] else gamma * V[s2])) / (ptr[i + 1] - ptr[i])"
  tests: [tests/unit/test_optimality.py, -k, "gamble or expected_value"]
- id: gym-reading-neighbours-reversed
  file: predtransfer/envs/gym_tabular/readings.py
  find: "            d[s] += int(kind) * 4 ** i"
  replace: "            d[s] += int(kind) * 4 ** (len(moves) - 1 - i)"
  tests: [tests/unit/test_gym_tabular.py, -k, by_hand]
- id: gym-terminal-ignored
  file: predtransfer/envs/gym_tabular/env.py
  find: "    terminal[[s2 for s2, t in ends.items() if t]] = True"
  replace: "    terminal[[s2 for s2, t in ends.items() if t and False]] = True"
  tests: [tests/unit/test_gym_tabular.py, -k, "gymnasiums_own and frozen_lake_firm"]

# ------------------------------------------------------------- SARSA and Expected SARSA
- id: sarsa-bootstraps-from-the-action-taken-before
  file: predtransfer/learners/sarsa.py
  find: "Q[s, a] += alpha * (r + gamma * Q[s2, a2] - Q[s, a])"
  replace: "Q[s, a] += alpha * (r + gamma * Q[s2, a] - Q[s, a])"
  tests: [tests/unit/test_sarsa.py]
- id: expected-sarsa-greedy-expectation
  file: predtransfer/learners/expected_sarsa.py
  find: "return (1.0 - epsilon) * state_value(Q, terminal, s) + epsilon * (total / Q.shape[1])"
  replace: "return state_value(Q, terminal, s)"
  tests: [tests/unit/test_sarsa.py]
- id: expected-sarsa-terminal-worth-its-values
  file: predtransfer/learners/expected_sarsa.py
  find: "    if terminal[s]:\n        return 0.0\n    total = 0.0"
  replace: "    total = 0.0"
  tests: [tests/unit/test_sarsa.py, -k, terminal]
- id: on-policy-update-never-given-the-next-action
  file: predtransfer/core/algorithm.py
  find: "    release(env, ek, p, learner, a, counters)\n    return a"
  replace: "    release(env, ek, p, learner, np.int64(-1), counters)\n    return a"
  tests: [tests/integration/test_reference.py, -k, "no_transfer and sarsa and not expected and not dyna and not absorbing and not first"]
- id: on-policy-update-not-released-at-truncation
  file: predtransfer/core/algorithm.py
  find: "            if truncated:  # an on-policy learner's last update of the episode: no a' in s2\n                release(env, ek, p, learner, np.int64(-1), counters)\n"
  replace: ""
  tests: [tests/integration/test_minigrid.py, -k, "no_transfer and sarsa and not expected"]
- id: on-policy-update-at-once
  file: predtransfer/core/algorithm.py
  find: "    if learners.on_policy(learner) and not env.terminal[s2]:  # it waits for the next action"
  replace: "    if False:"
  tests: [tests/integration/test_algorithm.py, -k, per_step]
- id: sweep-points-draw-their-figures-again
  file: predtransfer/cli.py
  find: "            if _where(cfg) in _DRAWN:"
  replace: "            if False:"
  tests: [tests/integration/test_commands.py, -k, drawn_once]
- id: figures-drawn-on-workers-say-nothing
  file: predtransfer/analysis/figures.py
  find: "        print(text, end=\"\", flush=True)"
  replace: "        pass"
  tests: [tests/integration/test_commands.py, -k, drawn_once]
- id: holm-collects-all-the-garbage
  file: predtransfer/analysis/statistics.py
  find: "    gc.freeze()\n    try:"
  replace: "    try:"
  tests: [tests/unit/test_statistics.py, -k, garbage]
- id: holm-leaves-the-objects-frozen
  file: predtransfer/analysis/statistics.py
  find: "            gc.unfreeze()"
  replace: "            pass"
  tests: [tests/unit/test_statistics.py, -k, garbage]
- id: figures-drawn-in-the-workers-own-folder
  file: predtransfer/analysis/figures.py
  find: "    os.chdir(cwd)\n"
  replace: ""
  tests: [tests/integration/test_commands.py, -k, drawn_once]
