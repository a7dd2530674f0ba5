"""Results people can read: summary and section tables, Excel workbook, HTML report, plots."""

from .flows import chain_flows
from .tables import section_table, summary_table
from .writer import FORMATS, write_outputs

__all__ = ["summary_table", "section_table", "chain_flows", "write_outputs", "FORMATS"]
