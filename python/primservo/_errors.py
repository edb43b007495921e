"""The one exception of bad input."""
from __future__ import annotations


class ConfigError(ValueError):
    """A bad task (file, dict or argument): the message names the source and the key,
    as the executable's one-line errors do (exit status 2 there). ``key`` is that key
    ("scene[0].radius"), empty when the error is not about one key."""

    def __init__(self, message: str, key: str = ""):
        super().__init__(message)
        self.key = key
