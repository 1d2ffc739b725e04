"""Results: the Response container of one run, and what describes where it came from."""

from railbridge.results.describe import railbridge_version, scenario_record
from railbridge.results.response import Response

__all__ = ["Response", "railbridge_version", "scenario_record"]
