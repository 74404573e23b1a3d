"""Tactile perception: marker fields from GelSight-style images, flow patterns, events and the object-status timeline."""
