"""A plugin module whose import fails."""

raise ImportError("this plugin's dependency is missing")
