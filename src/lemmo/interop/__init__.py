"""Interchange with other tools' data sets (LeRobot): above the demonstration format and the tactile stage."""
