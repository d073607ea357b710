# The effect sizes the claims' verdicts are judged by (predtransfer/analysis/claims.py), fixed
# before the runs they judge; each with its reason. `make claims` and the studies read them.

# A control claim against prediction learned from scratch in the test task (G1-scratch,
# R-scratch) is about transfer: it earns *transfer* only when the 95% interval of the share of
# prediction's gain that is transfer, (prediction - scratch) / (prediction - no transfer), lies
# above this; *negligible transfer* when it lies below; else *undecided*. Ours: a tenth, below
# which the training task is not what makes prediction work.
transfer_share_minimum: 0.10

# A no-benefit claim (G3; R4's reading "no benefit") is judged one-sided: reproduced when the
# method's improvement on no transfer is shown to be below the margin (the one-sided 95% upper
# bound of the paired difference below it), not reproduced when shown above it (the lower
# bound above it), else inconclusive. The margin, in the metric's units: this share of
# transfer by prediction's effect on the metric in the same cell (mean prediction - mean no
# transfer, absolute). Ours: a benefit under a tenth of what transfer by prediction gives is no
# "significant benefit" in the paper's sense, which compares the methods with prediction.
no_benefit_margin: 0.10
# The same claims' verdicts at other margins, a sensitivity table in CLAIMS.md.
no_benefit_sensitivity: [0.02, 0.05, 0.10, 0.20]

# A compute-matched control binds when it spends at least this share of prediction's work a
# step (learners/: COMPUTE, means over seeds); below it its claim is *no evidence (the control
# does not bind)*. Ours: a control a tenth short of prediction's budget leaves room for the
# difference to be the computation.
binding_minimum: 0.90
