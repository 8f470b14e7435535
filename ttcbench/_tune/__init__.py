"""``ttcbench tune``: one tuning protocol for every estimator, on the dev split only."""
