site_name: ttcbench
site_description: Benchmarks of time-to-contact estimators for a mobile robot's single camera
docs_dir: docs
site_dir: build/site
exclude_docs: |
  hooks/
hooks:
  - docs/hooks/results.py
  - docs/hooks/claims.py
  - docs/hooks/parameters.py
  - docs/hooks/bench.py
  - docs/hooks/guide.py
theme:
  name: material
  features: [navigation.sections, navigation.top, content.code.copy, search.highlight]
markdown_extensions:
  - tables
  - admonition
  - attr_list
  - toc:
      permalink: true
  - pymdownx.highlight
  - pymdownx.superfences
nav:
  - Overview: index.md
  - The method and its estimators: method.md
  - Results: results.md
  - Splits, tuning and calibration: protocol.md
  - Metrics, confidence and warnings: metrics.md
  - Configuration: configuration.md
  - Parameters of every plugin: parameters.md
  - Data sources and datasets: data.md
  - Outputs: outputs.md
  - Use it on a robot: robot.md
  - Writing and submitting a plugin: plugins.md
  - Performance and running at scale: performance.md
  - Errors and exit codes: errors.md
  - Layout: layout.md
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
