"""Text faults the .cases format cannot hold: CR-only line ends, overlong
lines (and the byte-order mark on files the .cases cover less).

Each fault gets a message of its own naming it (src/io_node.c, io_lines),
status 2, and no output.  CRLF line ends stay accepted; a CR with more text
after it on the same line is what CR-only (old Mac) files look like, since
gdr then sees the whole file as one line.  Runtime: well under a second.
"""

import pytest

from conftest import describe, meshcheck, read_node, run_gdr

NODE = b"3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n"
POLY = b"3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n3 0\n1 1 2\n2 2 3\n3 3 1\n0\n"
CR_ONLY = "CR-only (old Mac) line ends; convert them to LF or CRLF"


def refused(tmp_path, files, args, *messages):
    for name, data in files.items():
        (tmp_path / name).write_bytes(data)
    proc = run_gdr(args, tmp_path)
    assert proc.returncode == 2, describe(proc)
    assert proc.stderr.startswith("gdr: "), describe(proc)
    for m in messages:
        assert m in proc.stderr, f"stderr lacks {m!r}\n" + describe(proc)
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(files), describe(proc)
    return proc


@pytest.mark.parametrize("final", [b"\r", b""], ids=["final-cr", "no-final-cr"])
def test_cr_only_node(tmp_path, final):
    data = NODE.replace(b"\n", b"\r").rstrip(b"\r") + final
    refused(tmp_path, {"in.node": data}, "-Q in.node", "gdr: in.node:1: ", CR_ONLY)


def test_cr_only_poly(tmp_path):
    refused(tmp_path, {"in.poly": POLY.replace(b"\n", b"\r")}, "-Qp in.poly",
            "gdr: in.poly:1: ", CR_ONLY)


def test_cr_only_after_lf_lines(tmp_path):
    """A file whose tail was pasted with CR-only ends: the line is named."""
    data = b"3 2 0 0\n1 0 0\n2 1 0\r3 0 1\r"
    refused(tmp_path, {"in.node": data}, "-Q in.node", "gdr: in.node:3: ", CR_ONLY)


def test_cr_only_longer_than_a_line_can_be(tmp_path):
    """A big CR-only file is one line over the length limit: the message is
    still about the line ends, the real fault."""
    lines = [b"20000 2 0 0"] + [b"%d %d 0" % (i + 1, i) for i in range(20000)]
    refused(tmp_path, {"in.node": b"\r".join(lines) + b"\r"}, "-Q in.node",
            "gdr: in.node:1: ", CR_ONLY)


def test_crlf_and_trailing_crs_are_still_read(tmp_path):
    """The same vertices, so the same mesh, as the LF file."""
    meshes = []
    for name, data in (("lf", NODE), ("crlf", NODE.replace(b"\n", b"\r\r\n"))):
        (tmp_path / f"{name}.node").write_bytes(data)
        proc = run_gdr(f"-Q {name}.node", tmp_path)
        assert proc.returncode == 0, describe(proc)
        meshcheck(tmp_path / f"{name}.1", "--points", tmp_path / "lf.node")
        meshes.append([(tmp_path / f"{name}.1.{ext}").read_bytes().split(b"\n# Generated")[0]
                       for ext in ("node", "ele")])
    assert meshes[0] == meshes[1]


def test_a_line_over_the_limit_names_the_limit(tmp_path):
    data = b"3 2 0 0\n1 0 0" + b" " * 65536 + b"\n2 1 0\n3 0 1\n"
    refused(tmp_path, {"in.node": data}, "-Q in.node",
            "gdr: in.node:2: line longer than 65536 bytes (the limit of gdr's readers")


def test_a_line_at_the_limit_is_read(tmp_path):
    first = b"1 0 0"
    data = b"3 2 0 0\n" + first + b" " * (65536 - len(first)) + b"\n2 1 0\n3 0 1\n"
    (tmp_path / "in.node").write_bytes(data)
    proc = run_gdr("-Q in.node", tmp_path)
    assert proc.returncode == 0, describe(proc)
    _, points, _, _ = read_node(tmp_path / "in.1.node")
    assert points == [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0)]
    meshcheck(tmp_path / "in.1", "--points", tmp_path / "in.1.node")


def test_a_bom_in_an_area_file(tmp_path):
    files = {"in.1.node": NODE, "in.1.ele": b"1 3 0\n1 1 2 3\n",
             "in.1.area": b"\xef\xbb\xbf1\n1 0.1\n"}
    refused(tmp_path, files, "-Qra in.1", "gdr: in.1.area:1: the file starts with a UTF-8 "
            "byte-order mark; save it as plain ASCII/UTF-8 without BOM")


def test_a_bom_alone(tmp_path):
    refused(tmp_path, {"in.node": b"\xef\xbb\xbf"}, "-Q in.node",
            "gdr: in.node:1: the file starts with a UTF-8 byte-order mark")
