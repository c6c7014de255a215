"""The irilike standard library: .irs files shipped as package data."""
