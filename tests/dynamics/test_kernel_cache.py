"""The package's kernel cache is dropped when any of its sources changes (dynamics._refresh_kernel_cache)."""

from dynamics import _refresh_kernel_cache


def test_cached_kernels_are_kept_for_the_same_sources_and_dropped_after_an_edit(tmp_path):
    package = tmp_path / "package"
    (package / "inner" / "__pycache__").mkdir(parents=True)
    (package / "__pycache__").mkdir()
    (package / "a.py").write_text("x = 1\n")
    (package / "inner" / "b.py").write_text("y = 2\n")
    _refresh_kernel_cache(package)  # the first digest
    cached = [package / "__pycache__" / "a.f-1.py311.nbi", package / "inner" / "__pycache__" / "b.g-2.py311.1.nbc"]
    for path in cached:
        path.write_bytes(b"kernel")
    bytecode = package / "__pycache__" / "a.cpython-311.pyc"
    bytecode.write_bytes(b"bytecode")
    _refresh_kernel_cache(package)
    assert all(path.exists() for path in cached)  # the sources as they were: kept
    (package / "inner" / "b.py").write_text("y = 3\n")  # an edit in another module than a's
    _refresh_kernel_cache(package)
    assert not any(path.exists() for path in cached)
    assert bytecode.exists()  # Python's own cache is not the package's to manage
    for path in cached:
        path.write_bytes(b"kernel")
    _refresh_kernel_cache(package)
    assert all(path.exists() for path in cached)
