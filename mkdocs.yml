site_name: railwatt
site_description: Energy simulation of electric railway vehicles, one train or many on one DC supply
docs_dir: docs
site_dir: site
strict: true
exclude_docs: |
  hooks.py
theme:
  name: material
  features: [navigation.sections, content.code.copy]
nav:
  - Home: index.md
  - Tutorial: tutorial.md
  - How-to:
      - Compare variants: howto/compare.md
      - The original tool's workbooks: howto/efficiency-workbook.md
      - A measured speed trace: howto/measured-trace.md
      - A battery for a gap in the catenary: howto/battery-gap.md
      - Eco-driving: howto/eco-driving.md
      - Parameter sweeps: howto/sweeps.md
      - Many trains on one DC network: howto/network.md
      - Rolling stock from OSRD: howto/osrd.md
  - Physics: physics.md
  - Reference:
      - Input files: reference/inputs.md
      - Options: reference/options.md
      - Summary keys: reference/summary.md
      - Time-series signals: reference/signals.md
      - Python API: reference/api.md
      - Decisions: decisions.md
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [python]
          options:
            show_source: false
            docstring_style: sphinx
            show_root_heading: true
hooks:
  - docs/hooks.py
markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
  - pymdownx.superfences
