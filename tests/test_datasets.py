"""Resolving the data directory, verifying files, and failing clearly when a file is missing."""

from __future__ import annotations

import shutil

import pytest

from ladar_core.io import datasets


@pytest.fixture
def isolated(monkeypatch, tmp_path):
    """No LADAR_DATA, no ../shared/data, and a cache inside tmp_path."""
    monkeypatch.delenv(datasets.ENV_VAR, raising=False)
    monkeypatch.setattr(datasets, "_project_root", lambda: tmp_path / "project" / "main")
    monkeypatch.chdir(tmp_path)
    cache = tmp_path / "cache"
    monkeypatch.setattr(datasets, "_cache_dir", lambda: cache)
    return tmp_path


def test_env_var_comes_first(isolated, monkeypatch, tmp_path):
    monkeypatch.setenv(datasets.ENV_VAR, str(tmp_path / "mine"))
    assert datasets.data_dir() == tmp_path / "mine"
    assert datasets.search_dirs()[0] == tmp_path / "mine"


def test_shared_data_beside_the_project_comes_next(isolated, tmp_path):
    shared = tmp_path / "project" / "shared" / "data"
    shared.mkdir(parents=True)
    assert datasets.data_dir() == shared.resolve()


def test_user_cache_is_the_fallback(isolated, tmp_path):
    assert datasets.data_dir() == tmp_path / "cache"


def test_fetch_finds_and_verifies_a_copy_named_by_the_env_var(
    isolated, monkeypatch, tmp_path, intel_log_path
):
    mine = tmp_path / "mine" / "radish"
    mine.mkdir(parents=True)
    shutil.copy(intel_log_path, mine / "intel.clf.bz2")
    monkeypatch.setenv(datasets.ENV_VAR, str(tmp_path / "mine"))
    assert datasets.fetch("radish/intel.clf.bz2", download=False) == mine / "intel.clf.bz2"


def test_fetch_rejects_an_altered_copy(isolated, monkeypatch, tmp_path, intel_log_path):
    mine = tmp_path / "mine" / "radish"
    mine.mkdir(parents=True)
    data = intel_log_path.read_bytes()
    (mine / "intel.clf.bz2").write_bytes(data[: len(data) // 2])
    monkeypatch.setenv(datasets.ENV_VAR, str(tmp_path / "mine"))
    with pytest.raises(datasets.DataIntegrityError, match="does not match the registered SHA-256"):
        datasets.fetch("radish/intel.clf.bz2", download=False)


def test_missing_file_offline_says_where_it_looked_and_what_to_do(isolated):
    with pytest.raises(datasets.DataNotFoundError, match="LADAR_DATA") as info:
        datasets.fetch("radish/aces.relations", download=False)
    assert "not found" in str(info.value)
    assert str(isolated / "cache") in str(info.value)


def test_failed_download_becomes_a_clear_error(isolated, monkeypatch):
    import pooch

    def offline(*args, **kwargs):
        raise ConnectionError("network is unreachable")

    monkeypatch.setattr(pooch, "retrieve", offline)
    with pytest.raises(datasets.DataNotFoundError, match="network is unreachable"):
        datasets.fetch("radish/intel.relations")


def test_download_is_compressed_and_verified(isolated, monkeypatch, tmp_path, aces_log_path):
    import bz2

    import pooch

    raw = tmp_path / "aces.clf"
    raw.write_bytes(bz2.decompress(aces_log_path.read_bytes()))
    calls = []

    def fake_retrieve(url, known_hash, fname, path, progressbar):
        calls.append((url, known_hash))
        return str(raw)

    monkeypatch.setattr(pooch, "retrieve", fake_retrieve)
    path = datasets.fetch("radish/aces.clf.bz2")
    assert path == tmp_path / "cache" / "radish" / "aces.clf.bz2"
    assert calls == [
        (
            datasets.REMOTE_BASE + "aces.clf",
            "sha256:" + datasets.REGISTRY["radish/aces.clf.bz2"].content_sha256,
        )
    ]
    assert bz2.decompress(path.read_bytes()) == raw.read_bytes()


def test_registry_hashes_match_the_shared_files(intel_log_path):
    for name in datasets.REGISTRY:
        path = datasets.find(name)
        if path is not None:
            assert datasets.fetch(name, download=False) == path


def test_unknown_name_lists_the_registry():
    with pytest.raises(KeyError, match=r"radish/intel\.clf\.bz2"):
        datasets.fetch("radish/nope.clf")
