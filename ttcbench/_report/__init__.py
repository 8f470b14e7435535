"""Presentation: a scored board and its cells as tables, terminal text, plots and report.html."""
