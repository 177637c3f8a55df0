"""Where the memory lives: explicit path, then $TASKEXEC_HOME, then the user data dir."""

from __future__ import annotations

from pathlib import Path

import platformdirs
import pytest

from knowledge.prior.paths import HOME_ENV, default_home, prior_store_path


def test_precedence(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    monkeypatch.setenv(HOME_ENV, str(tmp_path / "env"))
    assert default_home(tmp_path / "explicit") == tmp_path / "explicit"
    assert default_home() == tmp_path / "env"
    monkeypatch.delenv(HOME_ENV)
    assert default_home() == Path(platformdirs.user_data_dir("taskexec", appauthor=False))
    assert prior_store_path(tmp_path) == tmp_path / "prior.sqlite3"
