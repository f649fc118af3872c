"""The reports' Markdown as HTML, for the one page of ``reports.index`` (no JavaScript).

``markdown_to_html(text)`` understands what the reports write and nothing
more: ``#`` headings (levels 1-4, shifted down by ``shift``), paragraphs,
``*`` / ``-`` bullet lists, pipe tables (the second line ``|---|---:|``
gives the column alignment), images on a line of their own
(``![caption](file)`` -> a figure with its caption, linked to the file), and inline ``code``,
``**bold**``, ``[text](link)``.  Everything else is text, HTML-escaped.
``references(html)`` lists the files a page points at (``src`` and ``href``
values that are not URLs or fragments).
"""
from __future__ import annotations

import html
import re

_IMAGE = re.compile(r"^!\[([^\]]*)\]\(([^)\s]+)\)$")
_INLINE = re.compile(r"`([^`]+)`|\*\*([^*]+)\*\*|\[([^\]]+)\]\(([^)\s]+)\)")


def inline(text: str) -> str:
    """Escape ``text`` and render its inline code, bold and links."""
    out, pos = [], 0
    for m in _INLINE.finditer(text):
        out.append(html.escape(text[pos:m.start()]))
        code, bold, label, href = m.groups()
        if code is not None:
            out.append(f"<code>{html.escape(code)}</code>")
        elif bold is not None:
            out.append(f"<strong>{html.escape(bold)}</strong>")
        else:
            out.append(f'<a href="{html.escape(href)}">{html.escape(label)}</a>')
        pos = m.end()
    out.append(html.escape(text[pos:]))
    return "".join(out)


def figure(src: str, caption: str) -> str:
    """An image (linked to itself, to see it at full size) with its caption."""
    s = html.escape(src)
    return (f'<figure><a href="{s}"><img src="{s}" alt="{html.escape(caption)}"></a>'
            f"<figcaption>{inline(caption)}</figcaption></figure>")


def _cells(line: str) -> list:
    return [c.strip() for c in line.strip().strip("|").split("|")]


def _table(lines: list) -> str:
    head, rule, body = _cells(lines[0]), _cells(lines[1]), [_cells(x) for x in lines[2:]]
    align = ["right" if c.endswith(":") and not c.startswith(":") else
             "center" if c.startswith(":") and c.endswith(":") else "left" for c in rule]

    def row(cells, tag):
        return "<tr>" + "".join(
            f'<{tag} style="text-align:{align[i] if i < len(align) else "left"}">'
            f"{inline(c)}</{tag}>" for i, c in enumerate(cells)) + "</tr>"
    return ("<table>\n<thead>" + row(head, "th") + "</thead>\n<tbody>\n"
            + "\n".join(row(r, "td") for r in body) + "\n</tbody>\n</table>")


def markdown_to_html(text: str, shift: int = 0) -> str:
    """HTML of the reports' Markdown (module doc)."""
    blocks, para, items = [], [], []

    def flush():
        if para:
            blocks.append(f"<p>{inline(' '.join(para))}</p>")
            para.clear()
        if items:
            blocks.append("<ul>\n" + "\n".join(f"<li>{inline(i)}</li>" for i in items)
                          + "\n</ul>")
            items.clear()

    lines = text.splitlines()
    i = 0
    while i < len(lines):
        line = lines[i].rstrip()
        stripped = line.strip()
        if not stripped:
            flush()
        elif stripped.startswith("#"):
            flush()
            level = len(stripped) - len(stripped.lstrip("#"))
            h = min(level + shift, 6)
            blocks.append(f"<h{h}>{inline(stripped[level:].strip())}</h{h}>")
        elif stripped.startswith("|") and i + 1 < len(lines) \
                and re.match(r"^\|[\s:|-]+\|$", lines[i + 1].strip()):
            flush()
            j = i + 2
            while j < len(lines) and lines[j].strip().startswith("|"):
                j += 1
            blocks.append(_table([x.strip() for x in lines[i:j]]))
            i = j
            continue
        elif _IMAGE.match(stripped):
            flush()
            caption, src = _IMAGE.match(stripped).groups()
            blocks.append(figure(src, caption))
        elif stripped[:2] in ("* ", "- "):
            if para:
                flush()
            items.append(stripped[2:])
        elif items and line.startswith("  "):
            items[-1] += " " + stripped          # a list item's continuation line
        else:
            if items:
                flush()
            para.append(stripped)
        i += 1
    flush()
    return "\n".join(blocks)


_REF = re.compile(r'(?:src|href)="([^"]+)"')


def references(page: str) -> list:
    """The local files ``page`` refers to (src and href values, no URLs or #anchors)."""
    return [html.unescape(r) for r in _REF.findall(page)
            if not re.match(r"^[a-z]+:", r) and not r.startswith("#")]
