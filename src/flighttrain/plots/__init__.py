"""Figures from results datasets (matplotlib, PNG); one module per study."""
