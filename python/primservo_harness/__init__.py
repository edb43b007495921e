"""primservo harness: checks the primservo C++ application from the outside."""
__version__ = "0.1.0"
