site_name: gps-sumo
site_description: Guided Policy Search (model-based RL) for urban driving in SUMO, with CEM and SAC
docs_dir: docs
strict: true
# docs/results/ holds the stored result files (data, read by the bench scripts), not pages
exclude_docs: |
  /results/
  /hooks/
hooks:
  - docs/hooks/reference.py   # reference/cli.md and reference/config.md, from the code
theme:
  name: material
  features:
    - navigation.sections
    - navigation.indexes
    - content.code.copy
    - search.suggest
markdown_extensions:
  - admonition
  - attr_list
  - md_in_html
  - tables
  - toc:
      permalink: true
  - pymdownx.details
  - pymdownx.superfences
  - pymdownx.snippets:
      base_path: [!relative $config_dir]
      check_paths: true
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: ["."]
          options:
            docstring_style: sphinx
            show_source: false
            show_root_heading: true
            members_order: source
            filters: ["!^_"]
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
nav:
  - Home: index.md
  - Tutorials:
      - Your first run: tutorials/first_run.md
      - Your own road: tutorials/own_road.md
      - A real city network: tutorials/city_network.md
      - Overtaking: tutorials/overtaking.md
      - One network for many roads: tutorials/one_network.md
  - How-to guides:
      - Run a sweep (local pool): howto/sweeps.md
      - Run a sweep on Ray: ray.md
      - Evaluate a network on another road: howto/other_road.md
      - Generate roads: howto/generate.md
      - Docker: howto/docker.md
      - Replay in sumo-gui: replay.md
      - TensorBoard: howto/tensorboard.md
      - stable-baselines3 and gymnasium: howto/gymnasium_sb3.md
  - Reference:
      - Command line: reference/cli.md
      - Config keys: reference/config.md
      - Scenario keys: scenario_format.md
      - Observation: observation.md
      - Traffic lights: signals.md
      - Junctions (giving way): junctions.md
      - Environment: reference/environment.md
      - Run folder: reference/run_folder.md
      - Python API: reference/api.md
  - Results:
      - Overview: report/index.md
      - Paper comparison (report): results.md
      - GPS benchmark: bench/gps_benchmark.md
      - Overtaking (summary): report/overtaking.md
      - Overtaking (full report): overtaking.md
      - Overtaking (every seed): overtaking_seeds.md
      - One network (summary): report/one_network.md
      - One network (full report): global_policy.md
      - Roundabout recipe and stopping: report/roundabout.md
      - The signal task: report/signals.md
      - The give-way tasks: report/junctions.md
      - Generalisation: report/generalisation.md
      - Defaults chosen by measurement: report/defaults.md
      - Performance: report/performance.md
  - Design:
      - Architecture: design/architecture.md
      - The GPS core: design/gps_core.md
      - Reproducibility: reproducibility.md
      - Security: security.md
