# The documentation site. `make docs` installs the `docs` extra and builds it with
# `mkdocs build --strict -d out/site` (out/ is ignored by git). Pages are in docs/; the API reference is
# generated from the docstrings (Google style) by mkdocstrings, which reads the source statically
# (griffe): building the site imports nothing of elastoswim, JAX or scikit-fem.
site_name: elastoswim
site_description: A differentiable reduced-order model of an elastic two-sphere swimmer in Stokes flow (JAX)
docs_dir: docs
site_dir: out/site
strict: true

# Pages may link to repository files outside docs/ (tests, derivations, experiments): the site is built
# from docs/ alone, so such a link is reported (info), not fatal. A link to a missing page of the site
# (*.md) still fails the strict build: docs/hooks/links.py.
validation:
  omitted_files: info
  absolute_links: info
  unrecognized_links: info
  anchors: warn
  links:
    not_found: info
hooks:
  - docs/hooks/links.py
exclude_docs: |
  /hooks/

theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - navigation.footer
    - content.code.copy
    - search.highlight
  palette:
    - scheme: default
      toggle:
        icon: material/brightness-7
        name: Dark mode
    - scheme: slate
      toggle:
        icon: material/brightness-4
        name: Light mode

markdown_extensions:
  - admonition
  - tables
  - attr_list
  - toc:
      permalink: true
  - pymdownx.details
  - pymdownx.highlight:
      anchor_linenums: true
  - pymdownx.inlinehilite
  - pymdownx.superfences
  # Math: $...$ inline, $$...$$ display. arithmatex (generic mode) leaves the TeX in spans and divs of
  # class "arithmatex", which assets/katex-init.js renders with KaTeX, shipped with the site
  # (docs/assets/katex/: the pages render offline, no CDN).
  - pymdownx.arithmatex:
      generic: true

extra_javascript:
  - assets/katex/katex.min.js
  - assets/katex/contrib/auto-render.min.js
  - assets/katex-init.js

extra_css:
  - assets/katex/katex.min.css

plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: google
            docstring_section_style: table
            show_root_heading: true
            show_root_full_path: true
            show_source: false
            # The signature on its own line, formatted by ruff (in the docs extra; black works too).
            show_signature_annotations: true
            separate_signature: true
            line_length: 100
            signature_crossrefs: false
            members_order: source
            merge_init_into_class: true
            filters: ["!^_"]
            show_if_no_docstring: false
            heading_level: 2
            summary: false

nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Physics: physics.md
  - Numerics: numerics.md
  - Full-order reference: reference.md
  - How-tos:
      - Sweep a parameter grid: howto/sweep.md
      - Take a gradient: howto/gradient.md
      - Design a forcing: howto/design.md
      - Choose a method: howto/choose-method.md
      - Run on several devices: howto/devices.md
      - Build a scene of N spheres: howto/scenes.md
      - Add a new material: howto/new-material.md
  - API reference:
      - api/index.md
      - Parameters and configuration: api/params.md
      - Forcing: api/forcing.md
      - Fields, sphere and Faxén laws: api/fields.md
      - Couplings: api/couplings.md
      - Dynamics: api/dynamics.md
      - Relaxation: api/relaxation.md
      - Cycle means: api/cycle.md
      - Sweeps: api/sweep.md
      - Design: api/design.md
      - Method choice: api/choose.md
      - Full-order table: api/full_order.md
      - Calibrated variant: api/calibrated.md
      - Scenes: api/scene.md
      - Materials and pair tables: api/materials.md
      - Rigid pair: api/rigid_pair.md
      - Full-order solver: api/reference.md
      - Errors and warnings: api/errors.md
