"""Human-readable output: text summaries and tables (strings; the CLI prints them)."""
