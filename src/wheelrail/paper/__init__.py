"""Reproducing the reference paper: its cases and published numbers (``cases``), the comparison (``compare``,
numbers only) and the report (``report``)."""

from wheelrail.paper.cases import PAPER_CASES, PAPER_VALUES
from wheelrail.paper.report import report_markdown, run_paper

__all__ = ["PAPER_CASES", "PAPER_VALUES", "run_paper", "report_markdown"]
