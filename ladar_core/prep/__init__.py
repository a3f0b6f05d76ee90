"""Scan preparation: smoothing filters, levelling, deskewing, features, line extraction."""
