import numpy as np
import pytest

import surfvol


def oriented(F):
    """Triangles as rows starting at their smallest vertex (same orientation)."""
    F = np.asarray(F)
    k = F.argmin(axis=1)
    rows = np.arange(len(F))
    return np.stack([F[rows, k], F[rows, (k + 1) % 3], F[rows, (k + 2) % 3]], axis=1)


@pytest.mark.parametrize("name", ["fandisk", "eight", "blade", "knot2"])
@pytest.mark.parametrize("coder", ["fixed", "huffman", "arithmetic"])
@pytest.mark.parametrize("traversal", ["preorder", "postorder"])
def test_round_trip_up_to_the_permutations(meshes, name, coder, traversal):
    V, F = surfvol.read_mesh(str(meshes / f"{name}.off"))
    e = surfvol.encode_connectivity(V, F, coder=coder, traversal=traversal)
    assert isinstance(e.stream, bytes) and e.bits_per_vertex == 8 * len(e.stream) / len(V)
    T, n = surfvol.decode_connectivity(e.stream)
    assert n == len(V) and T.shape == F.shape and T.dtype == np.int32
    # Decoded triangle j is input triangle face_order[j], rotated by face_rotation[j].
    rows = F[e.face_order]
    k = e.face_rotation.astype(np.int64)
    r = np.arange(len(F))
    rotated = np.stack([rows[r, k], rows[r, (k + 1) % 3], rows[r, (k + 2) % 3]], axis=1)
    np.testing.assert_array_equal(e.vertex_order[T], rotated)
    # Positions follow vertex_order.
    V2 = V[e.vertex_order]
    np.testing.assert_array_equal(V2[T], V[rotated])


@pytest.mark.parametrize("name", ["fandisk", "eight", "turbine", "mech-holes-shark"])
@pytest.mark.parametrize("coder, smaller_than", [("tree_first", "arithmetic"), ("context", "tree_first")])
def test_postorder_coders_round_trip_and_size(meshes, tmp_path, name, coder, smaller_than):
    V, F = surfvol.read_mesh(str(meshes / f"{name}.off"))
    e = surfvol.encode_connectivity(V, F, coder=coder)
    T, n = surfvol.decode_connectivity(e.stream)
    rows = F[e.face_order]
    k = e.face_rotation.astype(np.int64)
    r = np.arange(len(F))
    np.testing.assert_array_equal(e.vertex_order[T], np.stack([rows[r, k], rows[r, (k + 1) % 3], rows[r, (k + 2) % 3]], 1))
    assert e.payload_bits <= surfvol.encode_connectivity(V, F, coder=smaller_than).payload_bits
    if coder == "tree_first":  # preorder: the shape first, then the offsets in the sets known top-down
        pre = surfvol.encode_connectivity(V, F, coder=coder, traversal="preorder")
        T_pre, _ = surfvol.decode_connectivity(pre.stream)
        np.testing.assert_array_equal(pre.vertex_order[T_pre], e.vertex_order[T])
    else:
        with pytest.raises(surfvol.InvalidInput, match="coder needs the postorder traversal"):
            surfvol.encode_connectivity(V, F, coder=coder, traversal="preorder")
    path = str(tmp_path / f"{name}.svc")
    surfvol.write_svc(path, V, F, coder=coder, position_bits=0)
    _, T2, info = surfvol.read_svc(path)
    assert info["coder"] == coder and np.array_equal(T2, T)


def test_stream_sizes_and_topology_counts(meshes):
    V, F = surfvol.read_mesh(str(meshes / "turbine.off"))  # genus 11
    e = surfvol.encode_connectivity(V, F, coder="fixed")
    assert e.splits == 22 and e.components == 1
    assert e.nodes == len(V) - 2 + 2 * e.splits
    assert (e.header_bits + e.table_bits + e.payload_bits + 7) // 8 == len(e.stream)


def test_bad_input_and_corrupt_streams():
    V = np.zeros((5, 3))
    with pytest.raises(surfvol.InvalidInput, match="non-manifold"):
        surfvol.encode_connectivity(V, np.array([[0, 1, 2], [0, 3, 4]]))
    with pytest.raises(ValueError, match="coder"):
        surfvol.encode_connectivity(V, np.array([[0, 1, 2]]), coder="lzma")
    stream = surfvol.encode_connectivity(V, np.array([[0, 1, 2], [0, 2, 3]])).stream
    with pytest.raises(surfvol.ParseError, match="byte 0"):
        surfvol.decode_connectivity(b"\x07" + stream[1:])
    with pytest.raises(surfvol.ParseError):
        surfvol.decode_connectivity(stream[:-1])
    with pytest.raises(surfvol.ParseError, match="limit"):
        surfvol.decode_connectivity(stream, max_triangles=1)


def test_stripify_draws_every_triangle(meshes):
    V, F = surfvol.read_mesh(str(meshes / "cow.off"))
    s = surfvol.stripify(V, F)
    drawn = []
    for strip in np.split(s.indices, np.flatnonzero(s.indices == -1)):
        strip = strip[strip >= 0]
        for k in range(len(strip) - 2):
            a, b, c = strip[k : k + 3]
            if k % 2:
                a, b = b, a
            if len({a, b, c}) == 3:
                drawn.append((a, b, c))
    expected = np.unique(oriented(F), axis=0)
    np.testing.assert_array_equal(np.unique(oriented(drawn), axis=0), expected)
    assert len(drawn) == len(F)
    assert s.cost == len(F) + 2 * s.strips + s.swaps and 0.55 < s.saving < 0.7
    assert s.face_strip.shape == (len(F),) and s.face_strip.max() == s.strips - 1
    assert surfvol.stripify(V, F, extension="greedy").cost >= s.cost
    with pytest.raises(ValueError, match="extension"):
        surfvol.stripify(V, F, extension="best")


def test_svc_files(meshes, tmp_path):
    V, F = surfvol.read_mesh(str(meshes / "elephant.off"))
    path = str(tmp_path / "elephant.svc")
    e = surfvol.write_svc(path, V, F, coder="huffman", position_bits=20)
    V2, T, info = surfvol.read_svc(path)
    assert info == {"coder": "huffman", "traversal": "postorder", "position_bits": 20, "num_vertices": len(V)}
    extent = V.max(axis=0) - V.min(axis=0)
    assert (np.abs(V2 - V[e.vertex_order]) <= extent / (2 * (2**20 - 1)) * (1 + 1e-9)).all()
    np.testing.assert_array_equal(np.unique(oriented(e.vertex_order[T]), axis=0), np.unique(oriented(F), axis=0))
    surfvol.write_svc(path, V, F, position_bits=0)
    assert surfvol.read_svc(path)[0] is None
    data = bytearray(open(path, "rb").read())
    data[len(data) // 2] ^= 1
    open(path, "wb").write(bytes(data))
    with pytest.raises(surfvol.ParseError, match="checksum"):
        surfvol.read_svc(path)


def test_cli_conn_encode_decode_strips(cli, meshes, tmp_path):
    import json
    import subprocess

    src = meshes / "mech-holes-shark.off"
    svc, ply = tmp_path / "shark.svc", tmp_path / "shark.ply"
    p = subprocess.run([cli, "conn", "encode", str(src), str(svc), "--coder", "huffman", "--position-bits", "18",
                        "--json"], capture_output=True, text=True, check=True)
    report = json.loads(p.stdout)
    assert report["vertices"] == 5246 and report["triangles"] == 10192 and report["splits"] == 3
    assert report["bits"]["file"] == 8 * svc.stat().st_size
    assert report["bits_per_vertex"]["connectivity"] == pytest.approx(report["bits"]["connectivity"] / 5246)
    p = subprocess.run([cli, "conn", "decode", str(svc), str(ply), "--json"], capture_output=True, text=True, check=True)
    assert json.loads(p.stdout)["coder"] == "huffman"
    V, F = surfvol.read_mesh(str(src))
    V2, F2 = surfvol.read_mesh(str(ply))
    e = surfvol.encode_connectivity(V, F)
    np.testing.assert_array_equal(np.unique(oriented(e.vertex_order[F2]), axis=0), np.unique(oriented(F), axis=0))
    # PLY stores float32: quantization error plus float rounding.
    assert np.abs(V2 - V[e.vertex_order]).max() < 1e-3 * np.abs(V).max()
    p = subprocess.run([cli, "conn", "strips", str(src), "--json"], capture_output=True, text=True, check=True)
    strips = json.loads(p.stdout)
    s = surfvol.stripify(V, F)
    assert strips["cost"] == s.cost and strips["strips"] == s.strips and strips["saving"] == pytest.approx(s.saving)


def test_cli_conn_context_coder(cli, meshes, tmp_path):
    import json
    import subprocess

    src, svc = meshes / "fandisk.off", tmp_path / "fandisk.svc"
    p = subprocess.run([cli, "conn", "encode", str(src), str(svc), "--coder", "context", "--position-bits", "0",
                        "--json"], capture_output=True, text=True, check=True)
    V, F = surfvol.read_mesh(str(src))
    assert json.loads(p.stdout)["coder"] == "context"
    surfvol.write_svc(str(tmp_path / "same.svc"), V, F, coder="context", position_bits=0)
    assert svc.read_bytes() == (tmp_path / "same.svc").read_bytes()
    p = subprocess.run([cli, "conn", "decode", str(svc), str(tmp_path / "f.ply"), "--json"], capture_output=True,
                       text=True, check=True)
    assert json.loads(p.stdout)["coder"] == "context"


def test_cli_conn_errors(cli, tmp_path):
    import subprocess

    bad = tmp_path / "bad.svc"
    bad.write_bytes(b"SVC\x1a" + b"\x00" * 20)
    p = subprocess.run([cli, "conn", "decode", str(bad), str(tmp_path / "o.ply")], capture_output=True, text=True)
    assert p.returncode == 1 and "checksum" in p.stderr
    p = subprocess.run([cli, "conn", "encode", "in.off", "out.svc", "--coder", "zip"], capture_output=True, text=True)
    assert p.returncode == 2 and "--coder" in p.stderr
    p = subprocess.run([cli, "conn", "frobnicate"], capture_output=True, text=True)
    assert p.returncode == 2 and "subcommand" in p.stderr


@pytest.mark.parametrize("name", ["eight", "turbine"])
@pytest.mark.parametrize("traversal, tree_code", [("preorder", "zaks"), ("preorder", "letters"), ("postorder", "letters")])
@pytest.mark.parametrize("length_order", ["preorder", "inorder", "postorder", "level_order"])
def test_separate_streams_coder_round_trips(meshes, name, traversal, tree_code, length_order):
    V, F = surfvol.read_mesh(str(meshes / f"{name}.off"))
    e = surfvol.encode_connectivity(V, F, coder="separate", traversal=traversal, tree_code=tree_code,
                                    length_order=length_order)
    T, n = surfvol.decode_connectivity(e.stream)
    assert n == len(V)
    rows = F[e.face_order]
    k = e.face_rotation.astype(np.int64)
    r = np.arange(len(F))
    np.testing.assert_array_equal(e.vertex_order[T], np.stack([rows[r, k], rows[r, (k + 1) % 3], rows[r, (k + 2) % 3]], 1))


def test_separate_streams_coder_refuses_bad_options(meshes):
    V, F = surfvol.read_mesh(str(meshes / "eight.off"))
    with pytest.raises(surfvol.InvalidInput, match="Zaks tree code needs the preorder traversal"):
        surfvol.encode_connectivity(V, F, coder="separate", traversal="postorder", tree_code="zaks")
    with pytest.raises(surfvol.InvalidInput, match="length order must be 'preorder', 'inorder', 'postorder' or 'level_order'"):
        surfvol.encode_connectivity(V, F, coder="separate", length_order="levelorder")
    with pytest.raises(surfvol.InvalidInput, match="coder must be .* or 'tree_first_cleared', got 'zaks'"):
        surfvol.encode_connectivity(V, F, coder="zaks")


def test_cli_conn_separate_coder(cli, meshes, tmp_path):
    import json
    import subprocess

    src, svc = meshes / "fandisk.off", tmp_path / "fandisk.svc"
    p = subprocess.run([cli, "conn", "encode", str(src), str(svc), "--coder", "separate", "--traversal", "preorder",
                        "--tree-code", "zaks", "--length-order", "inorder", "--position-bits", "0", "--json"],
                       capture_output=True, text=True, check=True)
    out = json.loads(p.stdout)
    assert (out["coder"], out["tree_code"], out["length_order"]) == ("separate", "zaks", "inorder")
    V, F = surfvol.read_mesh(str(src))
    surfvol.write_svc(str(tmp_path / "same.svc"), V, F, coder="separate", traversal="preorder", tree_code="zaks",
                      length_order="inorder", position_bits=0)
    assert svc.read_bytes() == (tmp_path / "same.svc").read_bytes()
    _, T, info = surfvol.read_svc(str(svc))
    assert info["coder"] == "separate" and len(T) == len(F)


@pytest.mark.parametrize("name", ["cow", "elk", "fandisk"])  # 21, 9 and 1 interior valence-3 vertices
def test_valence_three_cleared_coder_round_trips(meshes, tmp_path, name):
    V, F = surfvol.read_mesh(str(meshes / f"{name}.off"))
    e = surfvol.encode_connectivity(V, F, coder="tree_first_cleared")
    T, n = surfvol.decode_connectivity(e.stream)
    assert n == len(V) and T.shape == F.shape
    rows = F[e.face_order]
    k = e.face_rotation.astype(np.int64)
    r = np.arange(len(F))
    np.testing.assert_array_equal(e.vertex_order[T], np.stack([rows[r, k], rows[r, (k + 1) % 3], rows[r, (k + 2) % 3]], 1))
    with pytest.raises(surfvol.InvalidInput, match="valence-3 cleared tree-first coder needs the postorder traversal"):
        surfvol.encode_connectivity(V, F, coder="tree_first_cleared", traversal="preorder")
    path = str(tmp_path / f"{name}.svc")
    surfvol.write_svc(path, V, F, coder="tree_first_cleared", position_bits=0)
    _, T2, info = surfvol.read_svc(path)
    assert info["coder"] == "tree_first_cleared" and np.array_equal(T2, T)
