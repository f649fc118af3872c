"""``reports/out/index.html``: every report on one page (HTML and CSS, no JavaScript).

``python -m reports all`` runs this last (reports.REPORTS): ``write`` reads
each report's ``NAME.md`` from the output folder, renders it with
``reports.html`` (its tables as HTML tables -- the paper's numbers are the
columns beside ours -- its images as figures with their captions), links
``NAME.md`` and ``NAME.json``, and shows the folder's other PNGs (those no
report's Markdown shows, e.g. the precision plots) with a one-line caption
each (``caption``).  A report not written yet is listed as such, without
links.  ``report()`` is the page's list of reports (golden data).
"""
from __future__ import annotations

import html
import re
from pathlib import Path

from . import REPORTS
from .html import figure, markdown_to_html

TITLE = "PixelFlow shading, rebuilt: the paper's tables and pictures beside ours"
STYLE = """body { font-family: sans-serif; max-width: 72em; margin: 1em auto; padding: 0 1em;
  color: #222; line-height: 1.4; }
table { border-collapse: collapse; margin: 0.6em 0; font-size: 0.9em; }
th, td { border: 1px solid #ccc; padding: 0.15em 0.45em; }
th { background: #eee; }
tr:nth-child(even) td { background: #fafafa; }
figure { display: inline-block; margin: 0.5em 1em 0.5em 0; vertical-align: top; }
figure img { max-width: 40em; width: auto; height: auto; border: 1px solid #ddd; }
figcaption { font-size: 0.85em; color: #555; max-width: 40em; }
section { border-top: 2px solid #bbb; margin-top: 1.5em; }
nav li { margin: 0.1em 0; }
code { background: #f2f2f2; padding: 0 0.2em; }"""


def names() -> list:
    return [n for n in REPORTS if n != "index"]


def report() -> dict:
    return {"title": TITLE, "reports": names(), "page": "index.html"}


def markdown(data: dict) -> str:
    lines = [f"# {data['title']}", "", f"The page: [{data['page']}]({data['page']}).", ""]
    lines += [f"* [{n}]({n}.md)" for n in data["reports"]]
    return "\n".join(lines) + "\n"


def caption(file: str) -> str:
    """A one-line caption for an image no report's Markdown shows."""
    m = re.fullmatch(r"precision_(\w+)\.png", file)
    if m:
        return (f"precision: the error of {m.group(1)} over its domain, exact variant in ulps "
                f"against float64 (top), fast variant as log2 of the relative error (bottom)")
    if file == "noise.png":
        return ("noise: the table-free Perlin noise in 16-bit fixed point and binary32, their "
                "difference, and 3-D slices (reports/noise_image.py)")
    return Path(file).stem.replace("_", " ")


def page(out_dir: Path, data: dict) -> str:
    out_dir = Path(out_dir)
    shown, sections, toc = set(), [], []
    for name in data["reports"]:
        md = out_dir / f"{name}.md"
        if not md.exists():
            toc.append(f"<li>{html.escape(name)}: not written yet (<code>make report</code>)</li>")
            continue
        text = md.read_text(encoding="utf-8")
        shown |= set(re.findall(r"!\[[^\]]*\]\(([^)\s]+)\)", text))
        links = [f'<a href="{name}.md">{name}.md</a>']
        if (out_dir / f"{name}.json").exists():
            links.append(f'<a href="{name}.json">{name}.json</a>')
        toc.append(f'<li><a href="#{name}">{html.escape(name)}</a> ({", ".join(links)})</li>')
        sections.append(f'<section id="{name}">\n<p class="files">{html.escape(name)}: '
                        f'{" | ".join(links)}</p>\n{markdown_to_html(text, shift=1)}\n</section>')
    others = sorted(p.name for p in out_dir.glob("*.png") if p.name not in shown)
    if others:
        figures = "\n".join(figure(f, caption(f)) for f in others)
        sections.append(f'<section id="other-images">\n<h2>Other images</h2>\n{figures}\n'
                        f"</section>")
        toc.append('<li><a href="#other-images">other images</a></li>')
    return ("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
            f"<title>{html.escape(data['title'])}</title>\n<style>\n{STYLE}\n</style>\n"
            f"</head>\n<body>\n<h1>{html.escape(data['title'])}</h1>\n"
            "<p>Written by <code>make report</code> (<code>python -m reports all</code>): each "
            "report's tables put the paper's numbers (M. Olano and A. Lastra, SIGGRAPH 1998) "
            "beside ours.  Wall-clock figures are in the <code>*.timings.json</code> files, "
            "not here.</p>\n"
            f"<nav><ul>\n{chr(10).join(toc)}\n</ul></nav>\n{chr(10).join(sections)}\n"
            "</body>\n</html>\n")


def write(out_dir: Path, data: dict) -> None:
    (Path(out_dir) / data["page"]).write_text(page(out_dir, data), encoding="utf-8")
