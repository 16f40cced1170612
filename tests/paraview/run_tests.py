"""Runs the ParaView plugin's tests (test_*.py here) with pytest inside pvpython or pvbatch, where
paraview.simple is importable: scripts/kinvis-paraview pvpython tests/paraview/run_tests.py."""
import os
import sys

import pytest

here = os.path.dirname(os.path.abspath(__file__))
sys.exit(pytest.main(["-q", "-p", "no:cacheprovider", here] + sys.argv[1:]))
