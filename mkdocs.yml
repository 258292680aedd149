# The physplan documentation. Build: mkdocs build --strict (tests/docs/test_docs.py does it in CI).
site_name: physplan
site_description: Physics-based task and motion planning, as a plugin framework
docs_dir: docs
theme:
  name: readthedocs
  highlightjs: true
  hljs_languages:
    - python
    - toml
    - bash
    - json
    - yaml
    - ini
repo_url: null
edit_uri: ""
markdown_extensions:
  - toc:
      permalink: true
  - tables
  - fenced_code
  - admonition
  - attr_list
  - def_list
  - md_in_html
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
nav:
  - Home: index.md
  - User guide:
      - Getting started: user-guide.md
      - Writing a scenario: scenarios.md
      - Reading the report: report.md
      - "An arm in space: pick and place": arm.md
      - Studies: studies.md
      - physplan and Unified Planning: unified-planning.md
      - Benchmarking with OMPL's tools: benchmarking.md
      - The TAMP benchmark in physics: tamp-benchmark.md
      - In a notebook: notebook.md
  - Architecture: architecture.md
  - Plugin author guide:
      - Overview and packaging: plugins/index.md
      - "Worked example: a cost model": plugins/cost-model.md
      - "Worked example: a kind of action": plugins/action-kind.md
      - A propagator: plugins/propagator.md
      - A task planner: plugins/task-planner.md
      - A motion planner: plugins/motion-planner.md
      - "The tracking motion planner: track": plugins/tracking.md
      - "The TAMP benchmark in physics: tamp": plugins/tamp.md
      - A knowledge source: plugins/knowledge-source.md
  - Reference:
      - Hooks: reference/hooks.md
      - Data models and units: reference/models.md
      - Ontology: reference/ontology.md
      - Command line: reference/cli.md
      - Report JSON Schema: reference/report-schema.md
  - Paper reproduction: paper.md
  - "Performance: physics inside the search": performance.md
  - Writing docs: contributing-docs.md
