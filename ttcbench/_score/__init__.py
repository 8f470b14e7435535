"""Scoring: metrics, leaderboard tables, reports and plots."""
