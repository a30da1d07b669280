site_name: chasebench
site_description: Build, compare and trust controllers for vision-based active tracking of a flying target by a chaser drone
docs_dir: docs
site_dir: site
strict: true

theme:
  name: material
  features:
    - navigation.sections
    - navigation.indexes
    - navigation.top
    - content.code.copy
    - search.suggest
  palette:
    - scheme: default
      primary: indigo
      toggle:
        icon: material/brightness-7
        name: Dark mode
    - scheme: slate
      primary: indigo
      toggle:
        icon: material/brightness-4
        name: Light mode

# the hook adds the committed figures under results/ to the site, so pages link them where they are
hooks:
  - docs/hooks/results_figures.py

exclude_docs: |
  hooks/

validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn

markdown_extensions:
  - admonition
  - attr_list
  - md_in_html
  - tables
  - toc:
      permalink: true
  - pymdownx.details
  - pymdownx.highlight
  - pymdownx.inlinehilite
  - pymdownx.superfences
  - pymdownx.snippets:
      base_path: ["."]
      check_paths: true

plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: ["."]
          options:
            docstring_style: google
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            members_order: source
            merge_init_into_class: true
            show_signature_annotations: true
            separate_signature: true
            filters: ["!^_"]

nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Tutorials:
      - tutorials/index.md
      - Plug in a controller: tutorials/controller.md
      - Plug in a detector or tracker: tutorials/detector.md
      - Plug in a target and a metric: tutorials/maneuver.md
      - Run a study and read it: tutorials/study.md
      - Tune the PID: tutorials/tune-pid.md
      - Train, evaluate and ship a PPO policy: tutorials/ppo.md
      - Distil the oracle into a student: tutorials/distill.md
      - Run a study on Ray: tutorials/ray.md
  - Concepts:
      - concepts/index.md
      - Design: concepts/design.md
      - Simulation: concepts/simulation.md
      - Targets and scenario distributions: concepts/targets.md
      - Perception: concepts/perception.md
      - Perception tuning: concepts/perception-tuning.md
      - Controller interface: concepts/controller-interface.md
      - Controllers: concepts/controllers.md
      - Metrics: concepts/metrics.md
      - Statistics: concepts/statistics.md
      - Determinism and resume: concepts/determinism.md
      - Large studies: concepts/large-studies.md
      - Trusted files: concepts/trusted-files.md
      - The paper: concepts/paper.md
  - Results:
      - results/index.md
      - Case studies: results/case-studies.md
      - Perception study: results/perception-study.md
      - Latency study: results/latency-study.md
      - Control analysis: results/control-analysis.md
      - Speed: results/speed.md
      - PPO experiments: results/ppo-experiments.md
      - Distillation: results/distillation.md
      - Ablations: results/ablations.md
      - The results folder: results/folder.md
  - Command line: cli.md
  - API reference:
      - reference/index.md
      - controllers.base: reference/controllers-base.md
      - controllers.registry: reference/controllers-registry.md
      - controllers.distilled: reference/controllers-distilled.md
      - sim.config: reference/sim-config.md
      - sim.env: reference/sim-env.md
      - sim.privileged: reference/sim-privileged.md
      - perception.registry: reference/perception-registry.md
      - perception.pipeline: reference/perception-pipeline.md
      - Study harness: reference/harness.md
  - Changelog: changelog.md
  - Citing: citing.md
