"""For the tests of the project's checkers (tests/*_check.py): run a checker on a
small tree of files written into a temporary directory."""
import pathlib
import subprocess
import tempfile


def run_on_tree(files, command):
    """Write {relative path: text} into a fresh directory, run command(root) (a list of
    arguments) there, and return its exit status and its output, stdout then stderr."""
    with tempfile.TemporaryDirectory() as d:
        root = pathlib.Path(d)
        for path, text in files.items():
            (root / path).parent.mkdir(parents=True, exist_ok=True)
            (root / path).write_text(text)
        r = subprocess.run(command(root), capture_output=True, text=True)
        return r.returncode, r.stdout + r.stderr
