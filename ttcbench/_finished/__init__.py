"""Finished runs: read back a run folder, rebuild its tables, merge, compare, recommend.

Above running (:mod:`ttcbench._run`, which writes a run) and scoring (:mod:`ttcbench._score`,
a pure function of cells, options and policies): these commands start from a folder on disk.
"""
