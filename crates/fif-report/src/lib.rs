//! Reporting (being written).
