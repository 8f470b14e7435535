"""Third-party code in a child process of its own, and time limits on a call (leaf modules)."""
