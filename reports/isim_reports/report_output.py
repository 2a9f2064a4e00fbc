"""Writing the report: the HTML from its jinja2 template (autoescaped), and the atomic
installation of report.html and the figure folder.
"""

import os
import shutil
import tempfile

import jinja2

FIG_DIR = "report"


def _publishable(tmp):
    """mkdtemp/mkstemp make owner-only files; the report is for everyone who can read DIR."""
    for root, dirs, files in os.walk(tmp):
        for d in dirs:
            os.chmod(os.path.join(root, d), 0o755)
        for f in files:
            os.chmod(os.path.join(root, f), 0o644)
    os.chmod(tmp, 0o755)


def install(tmp, folder, html):
    """Puts the finished figure folder `tmp` in place of DIR/report/ and writes DIR/report.html,
    each by a rename (a previous report stays whole until then). Returns report.html's path."""
    _publishable(tmp)
    final = os.path.join(folder, FIG_DIR)
    html_path = os.path.join(folder, "report.html")
    fd, html_tmp = tempfile.mkstemp(prefix=".report.html.", dir=folder)
    old = None
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(html)
        os.chmod(html_tmp, 0o644)
        if os.path.lexists(final):
            old = tempfile.mkdtemp(prefix=".report-old-", dir=folder)
            os.rename(final, os.path.join(old, FIG_DIR))
        try:
            os.rename(tmp, final)
        except BaseException:
            if old:
                os.rename(os.path.join(old, FIG_DIR), final)
            raise
        os.replace(html_tmp, html_path)
    except BaseException:
        if os.path.exists(html_tmp):
            os.remove(html_tmp)
        raise
    finally:
        if old:
            shutil.rmtree(old, ignore_errors=True)
    return html_path


def render(context):
    """report.html from templates/campaign_report.html.j2 (autoescaped, undefined names fail)."""
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(os.path.join(os.path.dirname(__file__), "templates")),
                             autoescape=True, undefined=jinja2.StrictUndefined, trim_blocks=True, lstrip_blocks=True)
    return env.get_template("campaign_report.html.j2").render(**context)
