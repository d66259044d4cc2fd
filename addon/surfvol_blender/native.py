"""Loads the native module ``surfvol`` and explains why, if it cannot.

The packaged add-on carries the module as its subpackage ``surfvol/``: the
package ``__init__.py`` plus one compiled ``_surfvol.cpython-3XY-….so`` per
Python version it was built for (and the shared libraries those need, found
through their RPATH ``$ORIGIN``). Python picks the build whose file name ends
in one of ``importlib.machinery.EXTENSION_SUFFIXES``. For development, a
top-level ``surfvol`` on ``sys.path`` is accepted as a fallback.

After import, ``module`` is the loaded module (or None) and ``problem`` a
one-line message for the user (or None). The add-on registers either way, so
the panel can show ``problem`` instead of failing to enable.
"""
import importlib
import importlib.machinery
import os
import re
import sys

BUNDLE_DIR = os.path.join(os.path.dirname(__file__), "surfvol")
_BUILD_PATTERN = re.compile(r"^_surfvol(\..+)$")
_CPYTHON_TAG = re.compile(r"cpython-(\d)(\d+)")


def _python_version():
    return "{}.{}".format(*sys.version_info[:2])


def _build_label(suffix):
    """'3.11' for '.cpython-311-x86_64-linux-gnu.so', else the suffix itself."""
    match = _CPYTHON_TAG.search(suffix)
    return "{}.{}".format(*match.groups()) if match else suffix.lstrip(".")


def _label_order(label):
    """Sort key: Python versions numerically (3.9 before 3.10), then other suffixes."""
    parts = label.split(".")
    return (0, [int(p) for p in parts], "") if all(p.isdigit() for p in parts) else (1, [], label)


def bundled_builds(directory=BUNDLE_DIR):
    """File-name suffixes of the compiled modules in `directory`, sorted."""
    try:
        names = os.listdir(directory)
    except OSError:
        return []
    return sorted(m.group(1) for m in map(_BUILD_PATTERN.match, names) if m and m.group(1).endswith(".so"))


def diagnose(error, directory=BUNDLE_DIR, suffixes=None):
    """A message saying why the bundled module in `directory` did not import.

    `error` is the ImportError; `suffixes` defaults to this interpreter's
    ``importlib.machinery.EXTENSION_SUFFIXES``.
    """
    suffixes = importlib.machinery.EXTENSION_SUFFIXES if suffixes is None else suffixes
    python = _python_version()
    if not os.path.isdir(directory):
        return (f"surfvol native module not found: this add-on has no bundled 'surfvol' folder "
                f"({directory}); install a zip made by tools/package_addon.py")
    builds = bundled_builds(directory)
    if not any(build in suffixes for build in builds):
        found = ", ".join(sorted({_build_label(b) for b in builds}, key=_label_order)) or "none"
        return f"surfvol native module not found for Python {python} (found builds for: {found})"
    return f"surfvol native module for Python {python} failed to load: {error}"


def _load():
    """(module, problem): the bundled module, else a top-level one, else why not."""
    try:
        return importlib.import_module(".surfvol", __package__), None
    except ImportError as bundled_error:
        try:
            return importlib.import_module("surfvol"), None
        except ImportError:
            return None, diagnose(bundled_error)


module, problem = _load()
