"""Campaigns: many evaluations over a grid or list of settings, run on Ray, resumable."""
