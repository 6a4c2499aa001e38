"""Where the tests find the guideway binary: $GUIDEWAY_BINARY, else the build trees of the
README's build command; a test needing it is skipped, with the reason, when neither exists."""
import os
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def guideway_binary() -> str:
    env = os.environ.get("GUIDEWAY_BINARY")
    if env:
        return env
    for candidate in (ROOT / "build" / "release" / "guideway", ROOT / "build" / "guideway"):
        if candidate.exists():
            return str(candidate)
    pytest.skip("guideway binary not built (set GUIDEWAY_BINARY)")
