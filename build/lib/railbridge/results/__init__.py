"""Results: the Response container of one run."""

from railbridge.results.response import Response

__all__ = ["Response"]
