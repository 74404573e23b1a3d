"""Interchange with other tools' data: LeRobot data sets (`lerobot`) and ROS bags (`rosbag`), above the demonstration
format; only the command line (and the library calls it makes) reaches it."""
