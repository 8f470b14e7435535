"""Running: configuration, jobs, the per-frame pipeline, executors, stores."""
