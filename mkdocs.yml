site_name: mrfault
site_description: Real-time fault detection for magnetorheological dampers and hysteretic base isolators
docs_dir: docs
strict: true

theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy
    - search.highlight

markdown_extensions:
  - admonition
  - attr_list
  - md_in_html
  - tables
  - toc:
      permalink: true
  - pymdownx.highlight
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
          paths: [python]
          # Static only: the compiled classes are read from the stubs (_core.pyi), whose
          # docstrings are the Rust doc comments (scripts/stub_docstrings.py), never from
          # an extension module that happens to be built in place.
          load_external_modules: false
          options:
            allow_inspection: false
            extensions:
              - scripts/griffe_site.py:StubOverloads
              - scripts/griffe_site.py:ForwardedDetect
              - scripts/griffe_site.py:SphinxRoles
            docstring_style: numpy
            # A class's Parameters are its constructor's, which the stubs declare as
            # __new__ (PyO3's); griffe matches them against __init__ only. Completeness
            # both ways is checked by tests/test_docstrings.py instead.
            docstring_options:
              warn_unknown_params: false
            show_source: false
            show_root_heading: true
            show_root_full_path: false
            show_signature_annotations: true
            separate_signature: true
            members_order: source
            filters: ["!^_"]
            merge_init_into_class: true
            show_if_no_docstring: false
            docstring_section_style: list

nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Which one do I use: which-one.md
  - Guides:
      - Your sensors: sensors.md
      - Calibrating: calibrating.md
      - Calibration in depth: identification.md
      - Calibration that cannot mislead, and files: calibration-and-files.md
      - Thresholds and false alarms: thresholds.md
      - Decision stages (sequential, GLR): decision-stages.md
      - Evaluating: evaluating.md
      - The semi-active damper: mr_damper.md
      - Running it for years: running-for-years.md
  - Method: method.md
  - Architecture: architecture.md
  - Benchmarks: benchmarks.md
  - API reference:
      - reference/index.md
      - Streaming: reference/streaming.md
      - Offline: reference/offline.md
      - Model and faults: reference/model.md
      - Calibration and thresholds: reference/calibration.md
      - Evaluation: reference/evaluation.md
      - Errors and verdicts: reference/errors.md
      - Records, files, figures, command line: reference/modules.md
