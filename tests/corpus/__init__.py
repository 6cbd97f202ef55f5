"""The corpus of broken inputs (issue 14)."""
