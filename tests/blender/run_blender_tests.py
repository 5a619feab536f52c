"""Runs the add-on tests inside headless Blender (CTest entry point).

usage: run_blender_tests.py BLENDER ZIP CLI
Each case gets a fresh Blender process and a fresh user scripts folder into which the zip is
installed, so the tests see the add-on exactly as a user's Blender would: "main" and
"no-library" in background mode, "ui" in a window under Xvfb (modal operator, ESC).
"""
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))


def main():
    blender = sys.argv[1]
    zip_path, cli = (os.path.abspath(p) for p in sys.argv[2:4])
    failed = []
    for case in ("main", "no-library", "ui"):
        with tempfile.TemporaryDirectory(prefix="ridges-blender-") as tmp:
            env = dict(os.environ, BLENDER_USER_SCRIPTS=os.path.join(tmp, "scripts"),
                       BLENDER_USER_CONFIG=os.path.join(tmp, "config"), RIDGES_TMP=tmp)
            env.pop("RIDGES_LIBRARY", None)  # the bundled library must be the one found
            # Debian's Blender embeds the system Python and looks for its home through PATH: a
            # pyenv or virtualenv python3 first on PATH would hide the system's numpy.
            env["PATH"] = os.pathsep.join(["/usr/bin", env.get("PATH", "")])
            if case == "ui":
                # A real window (Xvfb, software OpenGL) and simulated events: modal run, ESC.
                cmd = ["xvfb-run", "-a", "-s", "-screen 0 1600x1000x24", blender,
                       "--factory-startup", "--enable-event-simulate", "--python",
                       os.path.join(HERE, "ui_tests.py"), "--", "--zip", zip_path]
            else:
                cmd = [blender, "-b", "--factory-startup", "--python-exit-code", "1",
                       "--python", os.path.join(HERE, "blender_tests.py"), "--", "--zip",
                       zip_path, "--cli", cli, "--case", case]
            print("+", " ".join(cmd), flush=True)
            r = subprocess.run(cmd, env=env, timeout=900)
            if r.returncode != 0:
                failed.append(case)
    if failed:
        print("failed cases:", ", ".join(failed))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
