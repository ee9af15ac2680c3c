site_name: xquad-sitl
site_description: A MAVLink software-in-the-loop ArduCopter emulator in Python
strict: true
theme:
  name: material
  features:
    - navigation.sections
    - content.code.copy
nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Running it: running.md
  - Python API: python-api.md
  - The protocol: protocol.md
  - ArduCopter compatibility: compatibility.md
  - Parameters: parameters.md
  - The model and the paper:
      - The model: model.md
      - "The paper's experiment": paper.md
  - The firmware: firmware.md
  - Tuning: tuning.md
  - Security and limits: security.md
  - Benchmark: benchmark.md
  - Development: development.md
  - Changelog: changelog.md
markdown_extensions:
  - tables
  - admonition
  - toc:
      permalink: true
  - pymdownx.superfences
  - pymdownx.snippets:
      base_path: ["."]
      check_paths: true
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [.]
          options:
            show_source: false
            docstring_style: sphinx
            show_root_heading: true
            members_order: source
            filters: ["!^_"]
validation:
  links:
    not_found: warn
    anchors: warn
    unrecognized_links: warn
