"""Runs pytest inside Blender and exits with its code.

    blender --background --factory-startup --python-exit-code 1 \\
        --python tests/blender/run_in_blender.py -- [pytest args, e.g. tests/blender -q]

The tests install the add-on through Blender's own operators, which write into
the user's configuration, scripts and extensions directories. So that a real
user setup is never touched, this script insists on the BLENDER_USER_*
variables below: if any is unset, it runs the same Blender command again with
all of them pointing into a fresh temporary directory (removed afterwards).
The zips under test come from $SURFVOL_DIST (default: <repo>/dist), see
conftest.py.
"""
import os
import subprocess
import sys
import tempfile

import bpy

USER_DIRECTORIES = {
    "BLENDER_USER_RESOURCES": "resources",
    "BLENDER_USER_CONFIG": "config",
    "BLENDER_USER_SCRIPTS": "scripts",
    "BLENDER_USER_DATAFILES": "datafiles",
    "BLENDER_USER_EXTENSIONS": "extensions",  # Blender 4.2+
}


def rerun_isolated():
    """Runs this Blender command again with user directories in a temporary directory."""
    with tempfile.TemporaryDirectory(prefix="surfvol-blender-test-") as home:
        env = dict(os.environ, TMPDIR=home)
        env.update({variable: os.path.join(home, name) for variable, name in USER_DIRECTORIES.items()})
        print(f"run_in_blender: Blender user directories in {home}", flush=True)
        return subprocess.run([bpy.app.binary_path, *sys.argv[1:]], env=env).returncode


def run_pytest():
    try:
        import pytest
    except ImportError:
        print(f"run_in_blender: pytest is not importable by Blender's Python {sys.version.split()[0]} "
              f"({sys.executable}); on Debian: apt-get install python3-pytest", file=sys.stderr)
        return 1
    args = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    # No .pytest_cache in the source tree; the caller's arguments come last.
    return int(pytest.main(["-p", "no:cacheprovider", *args]))


def main():
    if not all(os.environ.get(variable) for variable in USER_DIRECTORIES):
        return rerun_isolated()
    return run_pytest()


sys.exit(main())
