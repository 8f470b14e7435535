"""Scoring: per-frame scores, metrics, policies' warnings, ranking, intervals, the typed board."""
