"""lemmo: learning a task plan for contact-rich manipulation from one multi-modal demonstration (LEMMo-Plan)."""

__version__ = "0.1.0"
