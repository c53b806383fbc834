"""Human-readable output: text summaries and tables, and self-contained HTML reports
(strings; the CLI prints or writes them). The reports embed the figures of
`flightopt.plotting`: static ones as PNG (for print), interactive ones with plotly.js."""
