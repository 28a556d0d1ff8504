"""tools/exercise start and reset never lose a student's work: run on a copy of the
exercise's file in a scratch git repository, without building anything.

    python3 tests/exercise_workflow.py
"""
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

SOURCE = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(SOURCE / "tests" / "support"))
import needs  # noqa: E402

FILE = "src/probability/pdf_conversion.h"  # exercise 2.1, to_area_pdf


def run(root, *args):
    return subprocess.run([sys.executable, str(root / "tools" / "exercise.py"), *args], cwd=root,
                          capture_output=True, text=True)


def git(root, *args):
    subprocess.run(["git", *args], cwd=root, check=True, capture_output=True)


def expect(condition, what):
    if not condition:
        print(f"FAILED: {what}")
        sys.exit(1)
    print(f"ok: {what}")


def main():
    needs.require("git")
    with tempfile.TemporaryDirectory(prefix="edubpt-exercise-workflow-") as tmp:
        root = Path(tmp)
        for rel in ("tools/exercise.py", "tools/exercises.toml", FILE):
            (root / rel).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy(SOURCE / rel, root / rel)
        git(root, "init", "-q")
        git(root, "-c", "user.name=t", "-c", "user.email=t@t", "add", ".")
        git(root, "-c", "user.name=t", "-c", "user.email=t@t", "commit", "-qm", "start")
        path = root / FILE
        original = path.read_text()

        # An uncommitted change elsewhere in the file: start refuses, the file is untouched.
        edited = original.replace("#pragma once", "#pragma once\n// my note", 1)
        path.write_text(edited)
        r = run(root, "start", "2.1")
        expect(r.returncode == 2 and "uncommitted changes" in r.stderr,
               "start refuses a file with uncommitted changes (exit 2, says why)")
        expect(path.read_text() == edited, "the refused start leaves the file as it was")
        path.write_text(original)

        r = run(root, "start", "2.1")
        expect(r.returncode == 0 and "EXERCISE 2.1" in path.read_text(), "start puts the marked stub in")
        expect(run(root, "start", "1.1").returncode == 2, "a second start is refused while 2.1 is in progress")

        # The student writes an attempt and, elsewhere in the file, a note of their own.
        text = path.read_text()
        attempt = text.replace("return 0.0;", "return pdf_w * 42.0;  // my attempt")
        attempt = attempt.replace("#pragma once", "#pragma once\n// my note", 1)
        path.write_text(attempt)
        r = run(root, "reset")
        expect(r.returncode == 0, "reset succeeds")
        after = path.read_text()
        expect(after == original.replace("#pragma once", "#pragma once\n// my note", 1),
               "reset restores the original body and keeps the note outside the function")
        kept = list((root / ".exercise").glob("2.1-*.txt"))
        expect(len(kept) == 1 and "my attempt" in kept[0].read_text(), "reset keeps the attempt in .exercise/")
        expect(run(root, "reset").returncode == 2, "reset without an exercise in progress is refused")
        expect(run(root, "start", "9.9").returncode == 2, "an unknown exercise is refused")
    return 0


if __name__ == "__main__":
    sys.exit(main())
