"""Shared test configuration: make the helpers importable and keep hypothesis quick on CI."""

import sys
from pathlib import Path

from hypothesis import settings

sys.path.insert(0, str(Path(__file__).parent))

settings.register_profile("ci", max_examples=25, deadline=None)
settings.load_profile("ci")
