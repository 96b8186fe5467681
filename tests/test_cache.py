"""numba caches are cleared when any package source changes (railsim/_cache.py)."""

from railsim._cache import ensure_fresh, sources_hash


def test_caches_follow_the_sources(tmp_path):
    pkg = tmp_path / "pkg"
    (pkg / "sub" / "__pycache__").mkdir(parents=True)
    (pkg / "layout.py").write_text("A = 1\n")
    (pkg / "sub" / "kernel.py").write_text("import layout\n")
    cache = pkg / "sub" / "__pycache__" / "kernel.f-1.py311.nbi"
    stamp = pkg / "__pycache__" / "stamp"
    assert ensure_fresh(pkg, stamp)  # first time: no stamp, clears (nothing) and writes it
    cache.write_text("x")
    assert not ensure_fresh(pkg, stamp) and cache.exists()  # unchanged sources keep the cache
    (pkg / "layout.py").write_text("A = 2\n")  # another module's constant changes
    assert ensure_fresh(pkg, stamp) and not cache.exists()
    assert stamp.read_text() == sources_hash(pkg)
