# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""The product cites only documents in the repository: docs/conventions.md and its anchors."""

import pathlib
import re

ROOT = pathlib.Path(__file__).resolve().parents[2]
CONVENTIONS = ROOT / 'docs' / 'conventions.md'
PRODUCT = ('attitude_sim', 'config', 'bench', 'examples')


def _product_files():
    for part in PRODUCT:
        for f in sorted((ROOT / part).rglob('*')):
            if f.is_file() and f.suffix in ('.py', '.yaml', '.md', '.xml', '.txt'):
                yield f


def _anchors(markdown):
    """Return the anchors of a Markdown file's headings, as GitHub makes them."""
    out = set()
    for line in markdown.splitlines():
        m = re.match(r'#+ (.*)', line)
        if m:
            text = re.sub(r'[^\w\- ]', '', m.group(1).strip().lower())
            out.add(text.replace(' ', '-'))
    return out


def test_every_cited_anchor_of_the_conventions_exists():
    """Each ``docs/conventions.md#anchor`` the code cites is a heading of that page."""
    anchors = _anchors(CONVENTIONS.read_text())
    cited = {}
    for f in _product_files():
        for a in re.findall(r'docs/conventions\.md#([\w-]+)', f.read_text()):
            cited.setdefault(a, f.relative_to(ROOT))
    assert cited, 'no citation of docs/conventions.md found'
    missing = {a: str(f) for a, f in cited.items() if a not in anchors}
    assert not missing, missing


def test_no_citation_of_documents_users_do_not_have():
    """No "SPEC 1", "SPEC section 3" or issue numbers in the code, configs, benches, examples."""
    pattern = re.compile(r'\bSPEC\b(?!S)|\b[Ii]ssue [0-9]')
    bad = [f'{f.relative_to(ROOT)}:{i}: {line.strip()}'
           for f in _product_files()
           for i, line in enumerate(f.read_text().splitlines(), 1) if pattern.search(line)]
    assert not bad, bad
