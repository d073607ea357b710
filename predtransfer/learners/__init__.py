"""Environment-centric learners (Q-learning, model-based) and agent-centric predictors."""
