"""make html: execute notebooks headless and write static HTML pages that work offline, opened from disk.

nbconvert's lab template would load require.js, the widget manager and
MathJax from CDNs. The template ``kin_html`` (``tools/templates/kin_html``)
loads none of them: each panel shows its ``text/html`` fallback (the SVG of
its last state and the line saying to run the cell), and the equations are
typeset by MathJax 2 from the folder ``mathjax/`` copied beside the pages from
the ``jupyter-server-mathjax`` package (pinned in ``environment.txt``).

    python tools/static_html.py [--output-dir build/html] notebooks/01_forward_kinematics.ipynb ...
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TEMPLATES = ROOT / "tools" / "templates"
# the page's MathJax: the combined TeX configuration that the package ships, with the Safe extension
MATHJAX_URL = "mathjax/MathJax.js?config=TeX-AMS-MML_HTMLorMML-full,Safe"
# what a panel output shows first: its static picture, never the widget view (no widget manager runs)
PRIORITY = '["text/html","image/svg+xml","image/png","text/latex","text/markdown","text/plain"]'


def mathjax_folder() -> Path:
    """The MathJax 2 files that ``jupyter-server-mathjax`` ships."""
    import jupyter_server_mathjax

    return Path(jupyter_server_mathjax.__file__).parent / "static"


def command(notebooks: list[Path], output_dir: Path, *, execute: bool = True) -> list[str]:
    """The nbconvert command line that executes ``notebooks`` and writes their offline HTML into ``output_dir``.

    With ``execute=False`` the notebooks' saved outputs are converted as they are.
    """
    return [
        sys.executable,
        "-m",
        "jupyter",
        "nbconvert",
        "--to",
        "html",
        *(["--execute"] if execute else []),
        f"--TemplateExporter.extra_template_basedirs={TEMPLATES}",
        "--template",
        "kin_html",
        f"--HTMLExporter.mathjax_url={MATHJAX_URL}",
        f"--NbConvertBase.display_data_priority={PRIORITY}",
        "--output-dir",
        str(output_dir),
        *map(str, notebooks),
    ]


def build(notebooks: list[Path], output_dir: Path, *, execute: bool = True) -> None:
    """Write ``output_dir/<name>.html`` for each notebook, and MathJax beside them."""
    output_dir.mkdir(parents=True, exist_ok=True)
    shutil.copytree(mathjax_folder(), output_dir / "mathjax", dirs_exist_ok=True)
    subprocess.run(command(notebooks, output_dir, execute=execute), check=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--output-dir", type=Path, default=ROOT / "build" / "html")
    parser.add_argument("notebooks", type=Path, nargs="+")
    args = parser.parse_args()
    build(args.notebooks, args.output_dir)


if __name__ == "__main__":
    main()
