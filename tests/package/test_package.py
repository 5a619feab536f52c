"""The add-on zip is self-contained: every shared library in it finds its dependencies inside the
unpacked folder or in the base system (glibc, libstdc++, libgcc_s), and libridges.so loads from
the unpacked copy, and with a mesh libridges_vdb.so, without any library of the build machine
beyond those.

usage: python3 test_package.py ZIP      (run by CTest)
This machine has the build's libraries in /usr/lib, so "it loads" proves nothing by itself: the
test checks where each one resolved (ldd) and where each one was mapped from (/proc/self/maps).
"""
import os
import re
import subprocess
import sys
import tempfile
import unittest
import zipfile

ZIP = ""
# What any Linux Blender runs with anyway. Written here, not taken from the packaging, so a too
# generous packaging shows up as a failure.
BASE_SYSTEM = re.compile(r"^(linux-vdso|ld-linux-x86-64|libc|libm|libmvec|libpthread|libdl|librt"
                         r"|libutil|libresolv|libanl|libstdc\+\+|libgcc_s)\.so(\.[0-9.]+)?$")
# No LD_LIBRARY_PATH or LD_PRELOAD of the caller may help the loader.
CLEAN_ENV = {k: v for k, v in os.environ.items() if not k.startswith("LD_")}

# Runs in a fresh python3: loads the library and prints the shared objects mapped by doing so,
# and the ones the process had before (a soname already loaded is reused, not loaded again).
LOAD_SCRIPT = r"""
import ctypes, sys
def mapped():
    with open("/proc/self/maps") as f:
        return {l.split(None, 5)[5].strip() for l in f if len(l.split(None, 5)) == 6
                and ".so" in l.rsplit("/", 1)[-1]}
before = mapped()
lib = ctypes.CDLL(sys.argv[1])
lib.ridges_abi_version.restype = ctypes.c_int
print("abi", lib.ridges_abi_version())
# A mesh (an octahedron) loads the OpenVDB readers, libridges_vdb.so, and what they need.
xyz = (ctypes.c_float * 18)(1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1)
tri = (ctypes.c_int * 24)(0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5)
job = ctypes.c_void_p()
lib.ridges_job_start_mesh.argtypes = [ctypes.c_void_p, ctypes.c_size_t, ctypes.c_void_p,
                                      ctypes.c_size_t, ctypes.c_void_p, ctypes.c_void_p,
                                      ctypes.POINTER(ctypes.c_void_p)]
lib.ridges_job_wait.argtypes = [ctypes.c_void_p]
lib.ridges_job_error.argtypes = [ctypes.c_void_p]
lib.ridges_job_error.restype = ctypes.c_char_p
lib.ridges_job_free.argtypes = [ctypes.c_void_p]
if lib.ridges_job_start_mesh(xyz, 6, tri, 8, None, None, ctypes.byref(job)) != 0:
    sys.exit("the mesh job did not start")
print("mesh job", lib.ridges_job_wait(job), lib.ridges_job_error(job).decode())
lib.ridges_job_free(job)
for path in sorted(mapped() - before):
    print("new", path)
for path in sorted(before):
    print("old", path)
"""


def is_shared_object(name):
    return re.search(r"\.so(\.[0-9.]+)?$", name) is not None


def needed(path):
    out = subprocess.run(["readelf", "-d", path], capture_output=True, text=True, check=True)
    return re.findall(r"\(NEEDED\)\s+Shared library: \[([^\]]+)\]", out.stdout)


def soname(path):
    out = subprocess.run(["readelf", "-d", path], capture_output=True, text=True, check=True)
    m = re.search(r"\(SONAME\)\s+Library soname: \[([^\]]+)\]", out.stdout)
    return m.group(1) if m else os.path.basename(path)


def ldd(path):
    """{soname: resolved path or None} as the loader would resolve them, without LD_*."""
    out = subprocess.run(["ldd", path], capture_output=True, text=True, env=CLEAN_ENV, check=True)
    found = {}
    for line in out.stdout.splitlines():
        m = re.match(r"\s*(\S+) => (not found|(\S+) \(0x)", line)
        if m:
            found[m.group(1)] = m.group(3)
        elif (m := re.match(r"\s*(/\S+) \(0x", line)):  # the loader itself
            found[os.path.basename(m.group(1))] = m.group(1)
    return found


class PackageTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory(prefix="ridges-package-")
        with zipfile.ZipFile(ZIP) as z:
            z.extractall(cls.tmp.name)
        cls.root = os.path.realpath(os.path.join(cls.tmp.name, "ridges"))
        cls.objects = sorted(os.path.join(d, f) for d, _, files in os.walk(cls.root)
                             for f in files if is_shared_object(f))

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def inside(self, path):
        return os.path.realpath(path).startswith(self.root + os.sep)

    def test_the_library_is_there(self):
        self.assertIn(os.path.join(self.root, "libridges.so"), self.objects)
        self.assertIn(os.path.join(self.root, "libridges_vdb.so"), self.objects)

    def test_every_dependency_resolves_inside_or_to_the_base_system(self):
        for obj in self.objects:
            resolved = ldd(obj)
            for name in needed(obj):
                with self.subTest(object=os.path.relpath(obj, self.root), needed=name):
                    if BASE_SYSTEM.match(name):
                        continue
                    self.assertIn(name, resolved)
                    self.assertIsNotNone(resolved[name], "not found")
                    self.assertTrue(self.inside(resolved[name]), "resolves to " + resolved[name])
            # What the loader would map for this object, directly or not.
            for name, path in resolved.items():
                with self.subTest(object=os.path.relpath(obj, self.root), resolved=name):
                    self.assertTrue(BASE_SYSTEM.match(name) or (path and self.inside(path)),
                                    f"{name} => {path}")

    def test_loads_from_the_unpacked_copy_only(self):
        r = subprocess.run([sys.executable, "-I", "-S", "-c", LOAD_SCRIPT,
                            os.path.join(self.root, "libridges.so")],
                           capture_output=True, text=True, env=CLEAN_ENV)
        self.assertEqual(r.returncode, 0, r.stderr)
        lines = [l.split(" ", 1) for l in r.stdout.splitlines()]
        self.assertGreater(int(dict(l for l in lines if l[0] == "abi")["abi"]), 0)
        new = [p for kind, p in lines if kind == "new"]
        old = {soname(p) for kind, p in lines if kind == "old"}
        for path in new:
            with self.subTest(mapped=path):
                self.assertTrue(self.inside(path) or BASE_SYSTEM.match(os.path.basename(path)),
                                "mapped from the system: " + path)
        # Nothing in the zip is dead weight: each copy was loaded, unless the process already
        # had that soname (python3 itself links libz, say) and the loader reused it.
        mapped = {os.path.realpath(p) for p in new}
        reused = []
        for obj in self.objects:
            with self.subTest(bundled=os.path.relpath(obj, self.root)):
                if os.path.realpath(obj) not in mapped:
                    self.assertIn(os.path.basename(obj), old, "bundled but not loaded")
                    reused.append(os.path.basename(obj))
        if reused:
            print("\nalready in the process, reused:", ", ".join(reused), file=sys.stderr)


if __name__ == "__main__":
    ZIP = os.path.abspath(sys.argv.pop(1))
    unittest.main(verbosity=2)
