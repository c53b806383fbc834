"""Reading scenarios and writing results (the CLI does the actual file writing)."""
