"""Evaluation: metrics, Monte Carlo experiments, results, time stamps, noise statistics."""
