"""Environment-centric learners L_e (q_learning.py: eq. 2; model_based.py: eq. 4 with
prioritized sweeping) and agent-centric predictors L_a (predictor.py: the tabular predictors;
mlp.py: the network domain's feed-forward network)."""

# method.prediction.predictor: gamma = 0 Q-learners (the paper) | per-pair sample means (the
# authors' code) | the feed-forward network (the network domain)
PREDICTORS = ("q_gamma0", "sample_mean", "mlp")
