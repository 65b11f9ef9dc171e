"""mkdocs hook: a link to a missing page of this site fails the strict build.

mkdocs.yml reports links whose target is not among the documentation files at level info only
(``validation: links: not_found: info``), so that pages may link to repository files outside docs/
(``../tests/test_x.py``, ``../derivation/x.py``) without breaking ``mkdocs build --strict``. That setting
would hide a mistyped link between pages too; this hook restores the check for links to Markdown pages
(``*.md``, with or without an anchor): a warning, which ``--strict`` turns into a failure.
"""

from __future__ import annotations

import logging
import posixpath
import re

log = logging.getLogger("mkdocs.hooks.links")

# Inline links and images, ``[text](target)`` or ``[text](target "title")``; code spans and fenced code
# are removed first, so a formula such as ``F_A[v_B](x_A)`` in backticks is not read as a link.
_LINK = re.compile(r"\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
_FENCE = re.compile(r"^(```|~~~).*?^\1", re.S | re.M)
_CODE = re.compile(r"(`+)(?:(?!\1).)+?\1", re.S)


def on_page_markdown(markdown, page, config, files):
    text = _CODE.sub("", _FENCE.sub("", markdown))
    known = {f.src_uri for f in files}
    for target in _LINK.findall(text):
        path = target.split("#", 1)[0]
        if "://" in path or path.startswith(("/", "mailto:")) or not path.endswith(".md"):
            continue
        resolved = posixpath.normpath(posixpath.join(posixpath.dirname(page.file.src_uri), path))
        if resolved not in known:
            log.warning(
                "Doc file '%s' links to the page '%s', which is not among the documentation files",
                page.file.src_uri,
                target,
            )
    return markdown
