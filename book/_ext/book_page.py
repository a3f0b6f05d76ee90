"""A Sphinx extension of the book (Jupyter Book's ``local_extensions`` in ``_config.yml``).

sphinx-togglebutton and sphinx-thebe add inline scripts after the HTML builder has started; with
Sphinx 7.4 each then appears twice on every page, and the second ``const THEBE_JS_URL`` is a
console error ("Identifier 'THEBE_JS_URL' has already been declared"). Here every page lists
each of its scripts once, in their order.
"""

from __future__ import annotations


def _key(script) -> tuple:
    attributes = getattr(script, "attributes", {}) or {}
    return (getattr(script, "filename", script) or "", tuple(sorted(attributes.items())))


def unique_scripts(app, pagename, templatename, context, doctree) -> None:
    """Drop the repeated entries of the page's ``script_files`` (the list is the builder's,
    restored after each page, so it is changed in place)."""
    scripts = context.get("script_files")
    if not scripts:
        return
    seen, unique = set(), []
    for script in scripts:
        if _key(script) not in seen:
            seen.add(_key(script))
            unique.append(script)
    scripts[:] = unique


def setup(app):
    app.connect("html-page-context", unique_scripts, priority=900)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
