# Jupyter Book 1.x configuration of the SCARA robot-control book.
# Build: `make book` (or `jupyter-book build --all .` from the repository root).
# The built site is self-contained: MathJax 3 and the ipywidgets HTML manager
# are served from the site itself (npm packages copied by book/vendor.py), and
# no page loads anything from another host.

title: Robot control with a SCARA
author: The SCARA book authors
copyright: "2025"
logo: ""

exclude_patterns:
  - _build
  - node_modules
  - .venv
  - book/_vendor
  - "**.ipynb_checkpoints"
  - README.md
  - tests
  - benchmarks
  - scara
only_build_toc_files: true

execute:
  execute_notebooks: force
  timeout: 300
  allow_errors: false
  stderr_output: show
  run_in_temp: false

parse:
  myst_enable_extensions:
    - amsmath
    - colon_fence
    - dollarmath
    - deflist
    - substitution
  myst_dmath_double_inline: true

bibtex_bibfiles:
  - book/references.bib

html:
  # a tiny committed SVG: without it browsers ask for /favicon.ico and log a 404
  favicon: book/favicon.svg
  use_edit_page_button: false
  use_repository_button: false
  use_issues_button: false
  use_multitoc_numbering: true
  home_page_in_navbar: true
  baseurl: ""
  extra_footer: ""
  analytics:
    google_analytics_id: ""
    plausible_analytics_domain: ""
  comments:
    hypothesis: false
    utterances: false

# No launch buttons: nothing on the pages points at an online service.
launch_buttons:
  binderhub_url: ""
  jupyterhub_url: ""
  colab_url: ""
  deepnote_url: ""
  thebe: false

repository:
  url: ""
  path_to_book: ""
  branch: main

latex:
  latex_documents:
    targetname: scara-book.tex

sphinx:
  # book/ on sys.path for the local extensions figure_links and parallel_read
  # (also listed in config.extensions below, which replaces Jupyter Book's list)
  local_extensions:
    figure_links: book/
    parallel_read: book/
  config:
    # numeric labels [1], [2], ... sorted by author: the report has no year
    # (an "alpha" label would read [Not]) and the alpha label of {\AA}str{\"o}m
    # reads [AAstromM09]
    bibtex_default_style: plain
    bibtex_reference_style: label
    html_context:
      # the pydata theme's script reads the page's data-mode from this; left
      # empty it logs "Got invalid theme mode" on every page
      default_mode: light
    # The full extension list (it replaces Jupyter Book's default list): the
    # defaults minus sphinx_thebe (its pages would name an online script) and
    # sphinx.ext.intersphinx (it would fetch inventories at build time).
    extensions:
      - sphinx_togglebutton
      - sphinx_copybutton
      - myst_nb
      - jupyter_book
      - sphinx_comments
      - sphinx_external_toc
      - sphinx_design
      - sphinx_book_theme
      - sphinxcontrib.bibtex
      - sphinx.ext.autodoc
      - sphinx.ext.napoleon
      - sphinx.ext.autosummary
      # [source] links from the API page to the highlighted package source, on this site
      - sphinx.ext.viewcode
      - sphinx_multitoc_numbering
      # the notebooks' figure links [Fig. 6.2](#fig-x) as numbered references,
      # as {numref} makes them (book/figure_links.py)
      - figure_links
      # declares two of the extensions above safe to read in parallel: the book
      # is read, and its notebooks executed, by several processes
      # (book/parallel_read.py; book/build.py runs Sphinx with -j)
      - parallel_read
    # a notebook cell that raises fails the build
    nb_execution_raise_on_error: true
    # Local copies of the browser assets (book/vendor.py fills book/_vendor;
    # its content is copied to the root of the site, _build/html/assets/...).
    html_extra_path:
      - book/_vendor
    # Sphinx resolves a relative mathjax_path against _static/.
    mathjax_path: ../assets/mathjax/tex-chtml.js
    # Widget pages load only the standalone HTML manager: embed.js bundles the
    # base, controls and output widgets and needs no require.js (embed-amd.js
    # is an AMD module that would need require.js and a CDN for other widgets).
    # mathjax-hub-shim.js comes first: embed.js typesets widget labels through
    # MathJax 2's MathJax.Hub.Queue, which MathJax 3 does not have; the shim
    # (written by book/vendor.py) forwards it to MathJax 3's typesetPromise.
    nb_ipywidgets_js:
      ../assets/mathjax-hub-shim.js: {}
      ../assets/html-manager/embed.js: {}
    # numpydoc-style docstrings in scara
    napoleon_google_docstring: false
    napoleon_numpy_docstring: true
    napoleon_use_rtype: false
    # keep "q, qd : array_like" as one entry (with use_param the description
    # would be repeated under each name)
    napoleon_use_param: false
    autodoc_member_order: bysource
    autodoc_typehints: description
    # types only where a parameter is documented (a grouped "a1, a2 : float" entry
    # would otherwise be followed by a second, undocumented list of the same names)
    autodoc_typehints_description_target: documented
    autosummary_generate: false
    # Cross-references of the API pages (book/api/*.md) that may stay unlinked: Python's
    # own classes named by autodoc's "Bases:" line (intersphinx is off, so nothing
    # outside this site can be linked). Every other reference must resolve;
    # tests/browser/test_site.py::test_api_cross_references_resolve checks the built
    # pages against this list (each entry: role, regular expression of the target).
    nitpick_ignore_regex:
      - [py:class, ValueError]
      - [py:class, RuntimeError]
