"""Shipped example lines with their parameters' provenance."""
