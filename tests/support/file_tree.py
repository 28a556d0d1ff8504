"""For the tests of the project's checkers (tests/*_check.py): run a checker on a
small tree of files written into a temporary directory."""
import pathlib
import subprocess
import sys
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


class CheckerCases:
    """The cases of one checker's test: expect() runs the checker, command(root), on a
    tree and keeps a failure unless its exit status is `code` and its output holds
    `text`; finish() prints the failures and the count, and exits 1 if there is any."""

    def __init__(self, name, command):
        self.name, self.command, self.count, self.failures = name, command, 0, []

    def expect(self, what, files, code, text=""):
        self.count += 1
        rc, out = run_on_tree(files, self.command)
        if rc != code or text not in out:
            self.failures.append(f"{what}: expected exit {code} and {text!r}, got exit {rc}: {out.strip()}")

    def finish(self):
        for failure in self.failures:
            print(failure)
        print(f"{self.name}: {self.count - len(self.failures)} of {self.count} cases as expected")
        sys.exit(1 if self.failures else 0)
