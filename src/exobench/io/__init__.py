"""File formats, configuration files and run directories."""
