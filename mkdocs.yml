site_name: hypersnake
site_description: Obstacle-avoiding follow-the-leader (tractrix) motion of snake robots, ropes and hair
repo_url: https://github.com/hypersnake/hypersnake
edit_uri: edit/main/docs/
docs_dir: docs
strict: true

theme:
  name: material
  features:
    - navigation.sections
    - content.code.copy

nav:
  - Home: index.md
  - User guide: guide.md
  - Beyond the paper: features.md
  - Scene files: scene-files.md
  - Guarantees: guarantees.md
  - Performance: performance.md
  - Sweeps on Dask: sweeps.md
  - Python API: api.md

markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
  - pymdownx.highlight
  - pymdownx.superfences

plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [python]
          options:
            docstring_style: numpy
            docstring_options:
              # Classes list their constructor's parameters; the stubs spell it __new__.
              warn_unknown_params: false
            # The extension's docs from its stub (the same text, python/sync_stub_docs.py).
            allow_inspection: false
            show_source: false
            show_root_heading: true
            show_root_full_path: false
            members_order: source
            filters: ["!^_"]
            show_signature_annotations: true
            separate_signature: true
            heading_level: 3
