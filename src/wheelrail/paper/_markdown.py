"""The report's HTML: its Markdown converted by Python-Markdown (tables included), set in the page template
``templates/report.html`` by jinja2 (autoescaped but for the converted body)."""

from __future__ import annotations

from pathlib import Path

__all__ = ["markdown_to_html"]

_TEMPLATES = Path(__file__).resolve().parent / "templates"


def markdown_to_html(md: str, title: str, footer: str = "") -> str:
    """HTML page of the report's Markdown (headings, paragraphs, lists, tables, images, emphasis, code).

    Examples
    --------
    >>> page = markdown_to_html("# A\\n\\n| x | y |\\n|---|---|\\n| 1 | 2 |", "t & u")
    >>> "<table>" in page and "<h1>A</h1>" in page and "<title>t &amp; u</title>" in page
    True
    """
    import jinja2
    import markdown
    from markupsafe import Markup

    from wheelrail import __version__

    env = jinja2.Environment(loader=jinja2.FileSystemLoader(_TEMPLATES), autoescape=True, keep_trailing_newline=True)
    body = markdown.markdown(md, extensions=["tables"], output_format="html")
    return env.get_template("report.html").render(title=title, body=Markup(body), footer=footer,
                                                  version=__version__)  # fmt: skip
