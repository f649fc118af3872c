"""reports/out/index.html: every report linked, every file it references present,
no JavaScript; and the Markdown-to-HTML rendering it relies on."""
import html
import re

from reports import REPORTS, index
from reports.__main__ import main as reports_main
from reports.html import markdown_to_html, references

CHEAP = ["table2", "table3", "table4", "noise"]


def test_markdown_tables_images_lists_and_inline():
    md = "\n".join(["# Title <x>", "", "Some `a<b` and **bold** and [a link](t.md).", "",
                    "| name | us |", "|---|---:|", "| add | 0.07 |", "| mul `x` | 2.00 |", "",
                    "![a caption](pic.png)", "", "* one", "* two", "  continued", "", "end"])
    out = markdown_to_html(md, shift=1)
    assert "<h2>Title &lt;x&gt;</h2>" in out
    assert "<code>a&lt;b</code>" in out and "<strong>bold</strong>" in out
    assert '<a href="t.md">a link</a>' in out
    assert '<th style="text-align:right">us</th>' in out
    assert '<td style="text-align:right">0.07</td>' in out and "<code>x</code>" in out
    assert ('<figure><a href="pic.png"><img src="pic.png" alt="a caption"></a>'
            '<figcaption>a caption</figcaption>') in out
    assert "<li>two continued</li>" in out and out.endswith("<p>end</p>")
    assert references(out) == ["t.md", "pic.png", "pic.png"]


def test_index_links_every_report_and_every_reference_exists(tmp_path):
    for name in CHEAP:
        assert reports_main([name, "--out", str(tmp_path)]) == 0
    # the slow reports: stand-ins with an image each (make report writes the real ones)
    slow = [n for n in REPORTS if n not in CHEAP + ["index"]]
    for name in slow:
        (tmp_path / f"{name}.md").write_text(f"# {name}\n\n| a | b |\n|---|---|\n| 1 | 2 |\n\n"
                                             f"![{name} picture]({name}_pic.png)\n")
        (tmp_path / f"{name}_pic.png").write_bytes(b"\x89PNG\r\n\x1a\n")
    (tmp_path / "precision_sin.png").write_bytes(b"\x89PNG\r\n\x1a\n")   # shown by no report
    assert reports_main(["index", "--out", str(tmp_path)]) == 0
    page = (tmp_path / "index.html").read_text()
    assert "<script" not in page.lower() and "javascript:" not in page.lower()
    refs = references(page)
    missing = [r for r in refs if not (tmp_path / r).exists()]
    assert missing == []
    for name in REPORTS:
        if name != "index":
            assert f"{name}.md" in refs, name
            assert f'id="{name}"' in page
    for png in sorted(p.name for p in tmp_path.glob("*.png")):
        assert png in refs, png                          # every image is on the page
    caption = re.search(r'<img src="precision_sin.png" alt="([^"]+)"', page).group(1)
    assert "sin" in html.unescape(caption)
    assert "<table>" in page and "613.15" not in page     # (table1 is a stand-in here)


def test_index_without_the_other_reports(tmp_path):
    index.write(tmp_path, index.report())
    page = (tmp_path / "index.html").read_text()
    assert references(page) == [] and "not written yet" in page
