"""Sphinx configuration of railbridge's documentation site.

Build it (warnings are errors, so the site cannot rot):

    python -m sphinx -W --keep-going -b html docs docs/_build/html

The pages are Markdown (MyST); the API reference comes from the docstrings (autodoc with
napoleon for the numpy-style sections); the gallery's scripts in ``examples/gallery`` are run
by sphinx-gallery on every build, so an example that no longer runs fails the build.
"""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
# Document the checked-out source, not whichever copy happens to be installed.
sys.path.insert(0, str(ROOT / "src"))

import railbridge  # noqa: E402

project = "railbridge"
author = "railbridge developers"
copyright = "railbridge developers, BSD-3-Clause"
release = railbridge.__version__
version = release

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.napoleon",
    "sphinx.ext.mathjax",
    "sphinx_gallery.gen_gallery",
]

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build", "Thumbs.db", ".DS_Store", "auto_examples/*.ipynb"]

# MyST: anchors for headings down to ### so that [text](page.md#a-heading) resolves.
myst_heading_anchors = 3
myst_enable_extensions = ["colon_fence", "deflist"]

# autodoc: the signatures' type hints in the description, members in source order; each
# page names the members it documents (``:members:``), so no object is documented twice.
autodoc_default_options = {"member-order": "bysource"}
autodoc_typehints = "description"
autosummary_generate = False
napoleon_numpy_docstring = True
napoleon_google_docstring = False
napoleon_use_ivar = True

sphinx_gallery_conf = {
    "examples_dirs": [str(ROOT / "examples" / "gallery")],
    "gallery_dirs": ["auto_examples"],
    "filename_pattern": r"/plot_",
    "within_subsection_order": "FileNameSortKey",
    "download_all_examples": False,
    "remove_config_comments": True,
    # Run every script on every build, even if it has not changed since the last one: the
    # code it calls may have.
    "run_stale_examples": True,
    # A script that raises fails the build (it is reported, then the build stops with an error).
    "only_warn_on_example_error": False,
    "show_memory": False,
    "matplotlib_animations": False,
}

html_theme = "furo"
html_title = f"railbridge {release}"
html_static_path: list[str] = []
