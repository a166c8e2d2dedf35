# The documentation site: `mkdocs build --strict` (a test runs it) or `mkdocs serve`.
# The pages are docs/*.md; tools/mkdocs_hooks.py adds README.md as the home page,
# config/README.md and CHANGELOG.md, and rewrites repository links to site links.
site_name: tdcbim
# where the site is served (GitHub Pages of CITATION.cff's repository): the 404 page's links
# start from it, not from the server's root
site_url: https://tdcbim.github.io/tdcbim/
site_description: A runnable reproduction of TD-CB-IM (Schembri, Mirolli & Baldassarre 2007)
docs_dir: docs
strict: true

hooks:
  - tools/mkdocs_hooks.py

# The published runs' MCAP logs stay in the repository, not in the site.
exclude_docs: |
  *.mcap
  results/in_progress/
# The published claims tables are pages of the site, linked from the results pages.
not_in_nav: |
  results/**/summary.md

validation:
  links:
    not_found: warn
    anchors: warn
    absolute_links: warn
    unrecognized_links: warn

theme:
  name: material
  font: false  # no web fonts: the site needs no other host
  features:
    - content.code.copy
    - navigation.sections
    - navigation.top
    - search.highlight

markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
  - pymdownx.highlight
  - pymdownx.superfences

nav:
  - Home: index.md
  - Does it reproduce?:
      - Paper scale: results-paper.md
      - Default scale: results-default.md
      - The RECON sweep: results-sweep.md
      - Beyond the paper: results-beyond.md
      - The adult sweep: results-adult-sweep.md
  - Use:
      - Workflow and outputs: workflow.md
      - Interruptions and checks: checks.md
      - Provenance checks: provenance-checks.md
      - Commands by example: commands.md
      - Command-line reference: cli.md
      - Config keys: config.md
      - Tables: tables.md
      - Watch a trace in Foxglove: foxglove.md
      - Gymnasium environment: gymnasium.md
      - The PPO baseline: baselines.md
      - On a cluster: cluster.md
      - Releases and RO-Crates: releases.md
  - Inside:
      - The model: model.md
      - Layout: layout.md
      - Performance: performance.md
      - Contributing and testing: contributing.md
      - Changelog: changelog.md
