"""The lecture app: the notebooks' panels served by Voila on this machine, one page a notebook (``make app``).

The pages are the small notebooks in ``app/`` (each builds the panels of the
course notebook of the same name, with the same data). Voila renders them with
the template ``kin`` (``app/share/voila/templates/kin``): Voila's lab template
less the stylesheets it would ask a CDN for, a listing page without an icon
font, and no jupytext extension in the page (it fails to load outside
JupyterLab). Everything the page loads comes from this server.

    python tools/lecture_app.py [--port 8866]
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
APP = ROOT / "app"
PORT = 8866  # Voila's usual port
# The page's JupyterLab extensions: the widgets' base and Voila's manager, and anywidget's front end; nothing else
# (jupytext's fails to load outside JupyterLab, ipympl's and ipylab's are not used)
EXTENSIONS = ("@jupyter-widgets/jupyterlab-manager", "@voila-dashboards/widgets-manager8", "anywidget")


def command(port: int = PORT) -> list[str]:
    """The Voila command line that serves the app on 127.0.0.1:``port``."""
    return [
        sys.executable,
        "-m",
        "voila",
        str(APP),
        "--no-browser",
        "--Voila.ip=127.0.0.1",
        f"--Voila.port={port}",
        "--Voila.port_retries=0",
        "--VoilaConfiguration.template=kin",
        "--VoilaConfiguration.classic_tree=True",
        *(f"--VoilaConfiguration.extension_allowlist={name}" for name in EXTENSIONS),
        # a closed page leaves its kernel running (Voila does not shut it down): stop kernels idle for 10 minutes
        # with no page connected (a page still open keeps its kernel however long it is idle)
        "--MappingKernelManager.cull_idle_timeout=600",
        "--MappingKernelManager.cull_interval=60",
        "--MappingKernelManager.cull_connected=False",
    ]


def environment(base: dict[str, str] | None = None) -> dict[str, str]:
    """The server's environment: the app's template found first on the Jupyter data path."""
    env = dict(os.environ if base is None else base)
    env["JUPYTER_PATH"] = os.pathsep.join(filter(None, [str(APP / "share"), env.get("JUPYTER_PATH")]))
    env.setdefault("MPLBACKEND", "Agg")
    env.setdefault("PYDEVD_DISABLE_FILE_VALIDATION", "1")
    return env


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--port", type=int, default=PORT)
    port = parser.parse_args().port
    print(f"kin's lecture app: http://127.0.0.1:{port}/ (Ctrl-C stops it)", flush=True)
    args = command(port)
    os.execve(args[0], args, environment())  # Voila itself, so that a signal that stops this stops the server


if __name__ == "__main__":
    main()
