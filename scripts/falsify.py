#!/usr/bin/env python3
"""Falsifier of the safety controller (see corobot/falsify.py and docs/falsification.md).

.venv/bin/python scripts/falsify.py --budget 500 --robots m16ib planar2 --dt 0.05 0.01
"""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from corobot.falsify import main  # noqa: E402

if __name__ == "__main__":
    sys.exit(main())
