"""Where the persistent robot memory lives on disk.

One helper, so that the command line, the memory facade and the benchmarks agree: the
directory given explicitly (``--memory PATH``), else ``$TASKEXEC_HOME``, else the user's
data directory for ``taskexec`` as platformdirs names it.
"""

from __future__ import annotations

import os
from pathlib import Path

import platformdirs

__all__ = ["HOME_ENV", "PRIOR_STORE_NAME", "default_home", "prior_store_path"]

#: Environment variable naming the memory directory.
HOME_ENV = "TASKEXEC_HOME"

#: File name of the ontology quadstore inside the memory directory.
PRIOR_STORE_NAME = "prior.sqlite3"


def default_home(explicit: Path | str | None = None) -> Path:
    """The memory directory: ``explicit`` if given, else ``$TASKEXEC_HOME``, else the user data dir.

    The directory is not created here; the stores create it when they first write.
    """
    if explicit is not None and str(explicit) != "":
        return Path(explicit).expanduser()
    env = os.environ.get(HOME_ENV)
    if env:
        return Path(env).expanduser()
    return Path(platformdirs.user_data_dir("taskexec", appauthor=False))


def prior_store_path(store_dir: Path | str) -> Path:
    """Path of the ontology quadstore inside ``store_dir``."""
    return Path(store_dir) / PRIOR_STORE_NAME
