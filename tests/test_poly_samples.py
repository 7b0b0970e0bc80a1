"""Triangle's own .poly files (the `triangle` package's data folder) read and
written back byte for byte by gdr's .poly reader and writer: the C unit test
test_poly_io run with GDR_TRIANGLE_DATA (`make unit` runs it without, so the
C tests need no Python).  The binary comes from $GDR_UNIT (the Makefile's
build folder of unit tests)."""

import os
import subprocess
from pathlib import Path

from conftest import REPO, need


def test_triangle_sample_files_round_trip():
    folder = Path(os.environ.get("GDR_UNIT", REPO / "build" / "cc" / "tests"))
    binary = need(str(folder / "test_poly_io"), "the C unit test of the .poly reader",
                  "build it with `make unit`, or point $GDR_UNIT at its folder")
    triangle = need("triangle", "Triangle's sample files")
    data = Path(triangle.__file__).parent / "data"
    proc = subprocess.run([str(binary)], env=dict(os.environ, GDR_TRIANGLE_DATA=str(data)),
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "triangle files compared: 6 of 6" in proc.stdout, proc.stdout + proc.stderr
