"""Object-centric skills and the robot interfaces they act through."""
