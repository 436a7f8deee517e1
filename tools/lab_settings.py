"""JupyterLab settings that the notebooks' panels need, written where JupyterLab and its server read them.

``make lab`` runs this before starting JupyterLab; the browser tests write the
same files for their throw-away server. Both go into this environment
(``.venv``), so they hold for every JupyterLab started from it:

* ``<prefix>/share/jupyter/lab/settings/overrides.json`` (merged with anything
  already there; a user can still change it in Settings):
  ``@jupyter-widgets/jupyterlab-manager:plugin`` ``saveState`` saves the state of
  the widgets with the notebook. A notebook saved after Run All then reopens
  with each panel restored as it was (sliders, figure, message) and a line on
  it saying to run the cell to use the sliders, instead of "Error displaying
  widget: model not found".
* ``<prefix>/etc/jupyter/jupyter_server_config.py``: the server sends on each
  kernel websocket without waiting (``TCP_NODELAY``). jupyter_server leaves
  tornado's default, Nagle's algorithm, on; with the browser's delayed
  acknowledgements every small message of a kernel round trip can wait for
  the previous one's acknowledgement, and a round trip on this machine takes
  ~58 ms instead of ~28 ms. A slider panel makes one round trip per frame.
  (Left alone if a ``jupyter_server_config.py`` that is not ours is there.)
"""

import json
import sys
from pathlib import Path

OVERRIDES = {"@jupyter-widgets/jupyterlab-manager:plugin": {"saveState": True}}

MARK = "# kin: kernel websockets without Nagle's algorithm (tools/lab_settings.py)"
SERVER_CONFIG = (
    MARK
    + """
def _kin_nodelay():
    try:
        from jupyter_server.services.kernels.websocket import KernelWebsocketHandler
    except ImportError:  # another server layout: leave it as it is
        return
    opened = KernelWebsocketHandler.open
    if getattr(opened, "_kin_nodelay", False):
        return

    async def open(self, *args, **kwargs):
        self.set_nodelay(True)  # every message leaves at once: no wait for the previous one's ACK
        return await opened(self, *args, **kwargs)

    open._kin_nodelay = True
    KernelWebsocketHandler.open = open


_kin_nodelay()
"""
)


def write(settings_dir):
    """Merge :data:`OVERRIDES` into ``settings_dir/overrides.json``; returns its path."""
    path = Path(settings_dir) / "overrides.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    current = json.loads(path.read_text()) if path.exists() else {}
    for plugin, values in OVERRIDES.items():
        current.setdefault(plugin, {}).update(values)
    path.write_text(json.dumps(current, indent=2) + "\n")
    return path


def write_server_config(config_dir):
    """Write :data:`SERVER_CONFIG` as ``config_dir/jupyter_server_config.py``; returns its path, or None if a
    configuration that is not ours is already there."""
    path = Path(config_dir) / "jupyter_server_config.py"
    path.parent.mkdir(parents=True, exist_ok=True)
    if path.exists() and not path.read_text().startswith(MARK):
        return None
    path.write_text(SERVER_CONFIG)
    return path


if __name__ == "__main__":
    prefix = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(sys.prefix)
    print(f"JupyterLab settings: {write(prefix / 'share' / 'jupyter' / 'lab' / 'settings')}")
    server = write_server_config(prefix / "etc" / "jupyter")
    print(f"Jupyter server: {server or 'an existing jupyter_server_config.py kept (no TCP_NODELAY)'}")
