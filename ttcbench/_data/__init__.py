"""``ttcbench data``: a registry of public datasets, fetched into a cache, and prepared."""
