#!/usr/bin/python3
"""Runs one test module of tools/train/tests for ctest: verbose (every skip's reason printed),
exit 0 on success, 1 on a failure, 77 (ctest's SKIP_RETURN_CODE) when every test skipped."""
import os
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

if __name__ == "__main__":
    suite = unittest.defaultTestLoader.loadTestsFromName(sys.argv[1])
    res = unittest.TextTestRunner(verbosity=2).run(suite)
    if not res.wasSuccessful():
        sys.exit(1)
    if res.testsRun and len(res.skipped) == res.testsRun:
        sys.exit(77)
